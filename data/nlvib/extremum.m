function [cbest, Xbest] = extremum(res, g, Xa, Xb, sgn)
  % The point of the solution curve R(X) = 0 between Xa and Xb where sgn*g(X) is largest:
  % golden section on the position c along the secant v, each trial on the plane v'X = c
  % (on_plane.m), to 1e-12 of |c|.
  v = (Xb - Xa)/norm(Xb - Xa);
  ca = v'*Xa; cb = v'*Xb; phi = (sqrt(5)-1)/2;
  x1 = cb - phi*(cb-ca); x2 = ca + phi*(cb-ca);
  X1 = on_plane(res, Xa + (x1-ca)*v, v, x1); X2 = on_plane(res, Xa + (x2-ca)*v, v, x2);
  f1 = sgn*g(X1); f2 = sgn*g(X2);
  while abs(cb - ca) > 1e-12*max(1,abs(ca))
    if f1 > f2
      cb = x2; x2 = x1; X2 = X1; f2 = f1; x1 = cb - phi*(cb-ca);
      X1 = on_plane(res, X2 + (x1-x2)*v, v, x1); f1 = sgn*g(X1);
    else
      ca = x1; x1 = x2; X1 = X2; f1 = f2; x2 = ca + phi*(cb-ca);
      X2 = on_plane(res, X1 + (x2-x1)*v, v, x2); f2 = sgn*g(X2);
    end
  end
  cbest = x1; Xbest = X1;
end
