% The reference numbers of data/nlvib/06_nma_reference.json. Run in NLvib's
% EXAMPLES/06_twoSprings_geometricNonlinearity folder (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex06_nma_reference"
% NLvib example 06, its nonlinear modal analysis exactly as the example runs it (EPMC by
% HB_residual 'NMA', H = 7, N = 4H + 1 = 29, mode 1, phase on q1, log10 a from -6 to -0.15,
% ds = 0.01, the default continuation options: the example's termination criterion is not passed
% to solve_and_continue), timed; then at log10 a = -5, -4, -3, -2, -1.5, -1 and -0.5 Newton on
% NLvib's own residual from the nearest continuation point before the first turn of log10 a, if
% any (newton_at.m). The system is damped (D = diag(2 zt1 om1, 2 zt2 om2)), so the modal damping
% ratio del is not zero. Writes 06_nma_reference.json.
addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
om1 = 1.13; om2 = 2; zt1 = 1e-3; zt2 = 5e-3;
M = eye(2); D = diag([2*zt1*om1 2*zt2*om2]); K = diag([om1^2 om2^2]);
p = [2 0; 1 1; 0 2; 3 0; 2 1; 1 2; 0 3];
E = [3*om1^2/2 om2^2/2; om2^2 om1^2; om1^2/2 3*om2^2/2; ...
    (om1^2+om2^2)/2*[1 0; 0 1; 1 0; 0 1]];
Fex1 = [1;1];
oscillator = System_with_PolynomialStiffnessNonlinearity(M,D,K,p,E,Fex1);
n = oscillator.n;
H = 7; N = 4*H+1; imod = 1; log10a_s = -6; log10a_e = -.15; inorm = 1;
om = sqrt(K(imod,imod)); phi = zeros(n,1); phi(imod) = 1;
Psi = zeros((2*H+1)*n,1); Psi(n+(1:n)) = phi;
x0 = [Psi;om;0];
ds = .01;
res = @(X) HB_residual(X,oscillator,H,N,'NMA',inorm);
Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
t0 = tic;
X = solve_and_continue(x0,res,log10a_s,log10a_e,ds,struct(),{},Solopt);
t_nma = toc(t0);
printf('points %d, NMA continuation %.3f s, log10 a up to %.6g, om %.6g\n', columns(X), t_nma, X(end,end), X(end-2,end));
rise = find(diff(X(end,:)) < 0, 1);
if isempty(rise), rise = columns(X); end
printf('monotonic in log10 a up to %.9g\n', X(end,rise));
fid = fopen('06_nma_reference.json','w');
fprintf(fid, '{\n  "source": "NLvib example 06 (EXAMPLES/06_twoSprings_geometricNonlinearity, M. Krack and J. Gross, GPL-3) at commit 69598c5 of github.com/maltekrack/NLvib",\n');
fprintf(fid, '  "how": "data/nlvib/ex06_nma_reference.m under GNU Octave 7.3 (octave --no-gui --eval \\"addpath(''<repo>/data/nlvib''); ex06_nma_reference\\" in NLvib''s EXAMPLES/06 folder): the example''s nonlinear modal analysis as it runs (EPMC, H = 7, N = 29, mode 1, phase on q1, log10 a -6 -> -0.15, damped), then at each log10 a of modes Newton on NLvib''s own HB_residual(..., ''NMA'') from the nearest continuation point before the first turn of log10 a (|dX| < 1e-13 |X|)",\n');
fprintf(fid, '  "model_file": "data/models/nlvib/06_two_springs_geometric.toml",\n  "harmonics": 7,\n  "samples": 29,\n  "mode": 1,\n  "phase_dof": 0,\n');
fprintf(fid, '  "linear_omega": %.17g,\n', om1);
fprintf(fid, '  "state_order": "NLvib''s Psi: [Q0 (q1, q2), Qc1, Qs1, ..., Qc7, Qs7], q = a (Q0 + sum_k Qc_k cos k om t + Qs_k sin k om t), modal mass of all harmonics 1",\n');
fprintf(fid, '  "continuation_points": %d,\n  "continuation_seconds": %.3f,\n', columns(X), t_nma);
targets = [-5 -4 -3 -2 -1.5 -1 -0.5];
targets = targets(targets <= X(end,rise));
write_modes(fid, res, X, rise, targets);
fclose(fid);
