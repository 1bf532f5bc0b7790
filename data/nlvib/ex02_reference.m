% The reference numbers of data/nlvib/02_reference.json. Run in NLvib's
% EXAMPLES/02_twoDOFoscillator_cubicSpring folder (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex02_reference"
% NLvib example 02, its harmonic balance part exactly (H = 7, N = 4H + 1 = 29, Om 0.8 -> 1.4),
% timed; then every turning point of Om and the peak of the x1 fundamental amplitude refined
% on NLvib's own HB_residual (extrema.m), and Newton at fixed Om (newton_at.m). Writes
% ex02_reference.txt and ex02_points.txt (report_reference.m).
addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
mi = [1 .05]; ki = [1 .0453 0]; di = [.002 .013 0]; Fex1 = [.11;0];
nonlinear_elements{1} = struct('type','cubicSpring','stiffness',1,'force_direction',[1;0]);
nonlinear_elements{2} = struct('type','cubicSpring','stiffness',.0042,'force_direction',[1;-1]);
oscillator = ChainOfOscillators(mi,di,ki,nonlinear_elements,Fex1);
n = oscillator.n; H = 7; N = 4*H+1; Om_s = .8; Om_e = 1.4;
Q1 = (-Om_s^2*oscillator.M + 1i*Om_s*oscillator.D + oscillator.K)\Fex1;
y0 = zeros((2*H+1)*length(Q1),1);
y0(length(Q1)+(1:2*length(Q1))) = [real(Q1);-imag(Q1)];
ds = .02;
Sopt = struct('Dscale',[1e-0*ones(size(y0));Om_s]);
res = @(X) HB_residual(X,oscillator,H,N,'FRF');
% Octave's optimset takes the solver's name, not a handle (the example's default options).
Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
t0 = tic;
X_HB = solve_and_continue(y0,res,Om_s,Om_e,ds,Sopt,{},Solopt);
t_hb = toc(t0);
amp = @(X) sqrt(X(n+1).^2 + X(2*n+1).^2);
report_reference('ex02', res, amp, X_HB, t_hb, [0.9 1.1 1.3]);
