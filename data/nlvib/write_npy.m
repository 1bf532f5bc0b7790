function write_npy(path, A)
  % Writes the real matrix A to `path` in NumPy's .npy format 1.0: little-endian float64,
  % C (row-major) order, shape (rows, cols).
  A = full(double(A));
  header = sprintf("{'descr': '<f8', 'fortran_order': False, 'shape': (%d, %d), }", rows(A), columns(A));
  pad = 64 - mod(10 + numel(header) + 1, 64);
  header = [header, repmat(' ', 1, pad), "\n"];
  fid = fopen(path, 'w', 'ieee-le');
  fwrite(fid, [147 double('NUMPY')], 'uint8'); fwrite(fid, [1 0], 'uint8');
  fwrite(fid, numel(header), 'uint16'); fwrite(fid, double(header), 'uint8');
  fwrite(fid, A.', 'float64');
  fclose(fid);
end
