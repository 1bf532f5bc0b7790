function [Q, R, it] = newton_at(res, Q, Om)
  % Newton on NLvib's residual at fixed Om from Q: stops when the step is below 1e-13 of |Q|
  % (or 50 iterations); returns the last residual.
  for it = 1:50
    [R, dR] = res([Q; Om]);
    dQ = dR(:, 1:end-1) \ R;
    Q = Q - dQ;
    if norm(dQ) <= 1e-13 * norm(Q), break; end
  end
  R = res([Q; Om]);
end
