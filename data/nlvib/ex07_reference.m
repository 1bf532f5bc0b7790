% The reference numbers of data/nlvib/07_reference.json. Run in NLvib's
% EXAMPLES/07_multiDOFoscillator_multipleNonlinearities folder (GNU Octave 7.3) with this folder
% on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex07_reference"
% NLvib example 07, its harmonic balance part exactly (ex07_system.m: H = 7, N = 2^10,
% Om 0.5 -> 2, from the example's linear start ex07_start.m), timed; then every turning point of
% Om and the peak of each DOF's fundamental amplitude refined on NLvib's own HB_residual
% (extrema.m), and Newton at fixed Om (newton_at.m). Writes ex07_reference.txt and
% ex07_points.txt (report_reference.m).
[oscillator, H, N, dKfric] = ex07_system();
n = oscillator.n; Om_s = .5; Om_e = 2;
x0 = ex07_start(oscillator, H, dKfric, Om_s);
ds = .005;
res = @(X) HB_residual(X,oscillator,H,N,'FRF');
% Octave's optimset takes the solver's name, not a handle (the example's default options).
Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
t0 = tic;
X_HB = solve_and_continue(x0,res,Om_s,Om_e,ds,struct(),{},Solopt);
t_hb = toc(t0);
amps = arrayfun(@(d) @(X) sqrt(X(n+d).^2 + X(2*n+d).^2), 1:n, 'UniformOutput', false);
report_reference('ex07', res, amps, X_HB, t_hb, [0.8 1.2 1.6]);
