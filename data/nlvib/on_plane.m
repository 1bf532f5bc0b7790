function X = on_plane(res, X, v, c)
  % Newton on R(X) = 0 together with the hyperplane v'X = c (res returns R and dR/dX).
  for it = 1:50
    [R, dR] = res(X);
    F = [R; v'*X - c];
    if norm(F) < 1e-13, break; end
    X = X - [dR; v'] \ F;
  end
  if norm(F) > 1e-10, error('on_plane: no convergence (|F| = %g)', norm(F)); end
end
