function [Xp, fold_X] = extrema(res, amp, X_HB)
  % The peak of amp and every turning point of Om (the last entry of X) of a continuation
  % X_HB (one point per column), each refined on the residual by extremum.m; the turning
  % points only when asked for.
  Om = X_HB(end,:);
  dOm = diff(Om);
  turns = find(sign(dOm(1:end-1)) ~= sign(dOm(2:end)));
  fold_X = zeros(rows(X_HB), 0);
  if nargout < 2, turns = []; end
  for k = turns
    % the turn lies between points k and k+2; Om is largest there if it rises then falls
    [~, fold_X(:,end+1)] = extremum(res, @(X) X(end), X_HB(:,k), X_HB(:,k+2), sign(dOm(k)));
  end
  a = arrayfun(@(k) amp(X_HB(:,k)), 1:columns(X_HB));
  [~, ip] = max(a);
  [~, Xp] = extremum(res, amp, X_HB(:,max(ip-1,1)), X_HB(:,min(ip+1,end)), 1);
end
