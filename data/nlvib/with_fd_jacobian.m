function [R, dR] = with_fd_jacobian(fun, X)
  % fun(X) and, when asked for, its Jacobian by central differences (step 1e-6 of max(1, |x_i|)).
  R = fun(X);
  if nargout > 1
    dR = zeros(numel(R), numel(X));
    for i = 1:numel(X)
      h = 1e-6*max(1, abs(X(i))); e = zeros(size(X)); e(i) = h;
      dR(:,i) = (fun(X + e) - fun(X - e))/(2*h);
    end
  end
end
