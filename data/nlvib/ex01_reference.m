% The reference numbers of data/nlvib/01_reference.json. Run in NLvib's EXAMPLES/01_Duffing
% folder (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex01_reference"
% NLvib example 01, its harmonic balance part exactly (its own HB_residual_Duffing, H = 7,
% N = 4H + 1 = 29, Om 0.5 -> 1.6, no analytic Jacobian), timed; then every turning point of Om
% and the peak of the fundamental amplitude refined on the same residual (extrema.m, with
% central-difference Jacobians, with_fd_jacobian.m), and Newton at fixed Om (newton_at.m).
% Writes ex01_reference.txt and ex01_points.txt (report_reference.m).
addpath('../../SRC');
mu = 1; zeta = 0.05; kappa = 1; gamma = 0.1; P = 0.18;
H = 7; N = 4*H+1; Om_s = .5; Om_e = 1.6;
Q = (-Om_s^2*mu+1i*Om_s*zeta+kappa)\P;
x0 = [0;real(Q);-imag(Q);zeros(2*(H-1),1)];
ds = .01;
Sopt = struct('jac','none');
residual = @(X) HB_residual_Duffing(X,mu,zeta,kappa,gamma,P,H,N);
% Octave's optimset takes the solver's name, not a handle (the example's default options).
Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
t0 = tic;
X_HB = solve_and_continue(x0,residual,Om_s,Om_e,ds,Sopt,{},Solopt);
t_hb = toc(t0);
res = @(X) with_fd_jacobian(residual, X);
amp = @(X) sqrt(X(2).^2 + X(3).^2);
report_reference('ex01', res, amp, X_HB, t_hb, [0.7 1.2 1.5]);
