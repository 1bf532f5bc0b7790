function write_modes(fid, res, X, rise, targets)
  % The "modes" array of a nonlinear-mode reference file, and the file's end: at each log10 a
  % of targets, Newton on NLvib's residual res at that log10 a from the nearest continuation
  % point among X(:, 1:rise) (newton_at.m); its om, del and Psi.
  fprintf(fid, '  "modes": [\n');
  for k = 1:numel(targets)
    [~, i0] = min(abs(X(end,1:rise) - targets(k)));
    [Y, R, it] = newton_at(res, X(1:end-1,i0), targets(k));
    printf('log10 a %g: residual %.2e after %d, om %.15g del %.15g\n', targets(k), norm(R), it, Y(end-1), Y(end));
    fprintf(fid, '    {"log10_amplitude": %.17g, "omega": %.17g, "damping_ratio": %.17g, "shape": [', targets(k), Y(end-1), Y(end));
    fprintf(fid, '%s', strjoin(arrayfun(@(v) sprintf('%.17g', v), Y(1:end-2)', 'UniformOutput', false), ', '));
    if k < numel(targets), fprintf(fid, ']},\n'); else, fprintf(fid, ']}\n'); end
  end
  fprintf(fid, '  ]\n}\n');
end
