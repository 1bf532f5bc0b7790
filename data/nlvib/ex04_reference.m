% The reference numbers of data/nlvib/04_reference.json. Run in NLvib's
% EXAMPLES/04_twoDOFoscillator_cubicSpring_NM folder (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex04_reference"
% NLvib example 04 (twoDOFoscillator_cubicSpring_NM1.m), its nonlinear modal analysis exactly
% (EPMC by HB_residual 'NMA', H = 9, N = 4H + 1 = 37, mode 1, phase on q2, log10 a from -1 to pi,
% ds = 0.013 and the example's Dscale), timed; then at log10 a = -0.5, 0, 0.5, 1, 1.5 Newton on
% NLvib's own residual from the nearest continuation point of the backbone's first rise of a (up to
% its first turn, where the internal-resonance loops begin; newton_at.m). Writes 04_reference.json.
addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
mi = [1 1]; ki = [1 1 1]; di = 0*ki;
nonlinear_elements = struct('type','cubicSpring','stiffness',.5,'force_direction',[1;0]);
oscillator = ChainOfOscillators(mi,di,ki,nonlinear_elements);
n = oscillator.n;
[PHI_lin,OM2] = eig(oscillator.K,oscillator.M);
[om_lin,ind] = sort(sqrt(diag(OM2))); PHI_lin = PHI_lin(:,ind);
H = 9; N = 4*H+1; imod = 1; log10a_s = -1; log10a_e = pi; inorm = 2;
om = om_lin(imod); phi = PHI_lin(:,imod);
Psi = zeros((2*H+1)*n,1); Psi(n+(1:n)) = phi;
x0 = [Psi;om;0];
ds = .013;
Sopt = struct('Dscale',[1e-1*ones(size(x0,1)-2,1);1;1e-8;1],'dynamicDscale',1);
res = @(X) HB_residual(X,oscillator,H,N,'NMA',inorm);
% Octave's optimset takes the solver's name, not a handle (the example's default options).
Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
t0 = tic;
X_HB = solve_and_continue(x0,res,log10a_s,log10a_e,ds,Sopt,{},Solopt);
t_nma = toc(t0);
printf('points %d, NMA continuation %.3f s, log10 a up to %.6g\n', columns(X_HB), t_nma, X_HB(end,end));
fid = fopen('04_reference.json','w');
fprintf(fid, '{\n  "source": "NLvib example 04 (EXAMPLES/04_twoDOFoscillator_cubicSpring_NM, M. Krack and J. Gross, GPL-3) at commit 69598c5 of github.com/maltekrack/NLvib",\n');
fprintf(fid, '  "how": "data/nlvib/ex04_reference.m under GNU Octave 7.3 (octave --no-gui --eval \\"addpath(''<repo>/data/nlvib''); ex04_reference\\" in NLvib''s EXAMPLES/04 folder): the example''s nonlinear modal analysis as written (EPMC, H = 9, N = 37, mode 1, phase on q2, log10 a -1 -> pi), then at each log10 a of modes Newton on NLvib''s own HB_residual(..., ''NMA'') from the nearest continuation point of the first rise of a, before first_turn where the internal-resonance loops begin (|dX| < 1e-13 |X|)",\n');
fprintf(fid, '  "model_file": "data/models/nlvib/04_two_dof_cubic_nm.toml",\n  "harmonics": 9,\n  "samples": 37,\n  "mode": 1,\n  "phase_dof": 1,\n');
fprintf(fid, '  "state_order": "NLvib''s Psi: [Q0 (q1, q2), Qc1, Qs1, ..., Qc9, Qs9], q = a (Q0 + sum_k Qc_k cos k om t + Qs_k sin k om t), modal mass of all harmonics 1",\n');
fprintf(fid, '  "continuation_points": %d,\n  "continuation_seconds": %.3f,\n', columns(X_HB), t_nma);
rise = find(diff(X_HB(end,:)) < 0, 1);
printf('first turn of log10 a at %.9g (om %.9g)\n', X_HB(end,rise), X_HB(end-2,rise));
fprintf(fid, '  "first_turn": {"log10_amplitude": %.17g, "omega": %.17g},\n', X_HB(end,rise), X_HB(end-2,rise));
targets = [-0.5 0 0.5 1 1.5];
write_modes(fid, res, X_HB, rise, targets);
fclose(fid);
