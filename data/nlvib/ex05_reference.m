% The reference numbers of data/nlvib/05_reference.json. Run in NLvib's
% EXAMPLES/05_twoDOFoscillator_tanhDryFriction_NM folder (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex05_reference"
% NLvib example 05 (twoDOFoscillator_tanhDryFriction_NM.m), its nonlinear modal analysis by harmonic
% balance exactly (EPMC by HB_residual 'NMA' with the example's force scale fscl, H = 21,
% N = 2^10, mode 1, phase on q2, log10 a from -1.5 to 1, ds = 0.01, default continuation options,
% started from the mode with q1 fixed), timed (continue_timed.m); then at log10 a = -1, -0.5, 0,
% 0.5 Newton on NLvib's own residual from the nearest continuation point of the backbone's first
% rise of a (newton_at.m). Writes 05_reference.json.
addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
mi = [.02 1]; ki = [0 40 600]; di = 0*ki;
W = [1;0];
nonlinear_elements = struct('type','tanhDryFriction','eps',.05,'friction_limit_force',5,'force_direction',W);
oscillator = ChainOfOscillators(mi,di,ki,nonlinear_elements);
n = oscillator.n;
B = eye(n); B(:,find(W)) = [];
[PHI_fixed,OM2] = eig(B'*oscillator.K*B,B'*oscillator.M*B);
[om_fixed,ind] = sort(sqrt(diag(OM2))); PHI_fixed = B*PHI_fixed(:,ind);
H = 21; N = 2^10; imod = 1; log10a_s = -1.5; log10a_e = 1; inorm = 2;
om = om_fixed(imod); phi = PHI_fixed(:,imod);
Psi = zeros((2*H+1)*n,1); Psi(n+(1:n)) = phi;
x0 = [Psi;om;0];
fscl = mean(abs(oscillator.K*phi));
res = @(X) HB_residual(X,oscillator,H,N,'NMA',inorm,fscl);
[X_HB, t_nma] = continue_timed(res, x0, log10a_s, log10a_e, .01, struct());
printf('points %d, NMA continuation %.3f s, log10 a up to %.6g\n', columns(X_HB), t_nma, X_HB(end,end));
rise = find(diff(X_HB(end,:)) < 0, 1);
if isempty(rise), rise = columns(X_HB); end
printf('first rise of log10 a up to %.9g (om %.9g)\n', X_HB(end,rise), X_HB(end-2,rise));
fid = fopen('05_reference.json','w');
fprintf(fid, '{\n  "source": "NLvib example 05 (EXAMPLES/05_twoDOFoscillator_tanhDryFriction_NM, M. Krack and J. Gross, GPL-3) at commit 69598c5 of github.com/maltekrack/NLvib",\n');
fprintf(fid, '  "how": "data/nlvib/ex05_reference.m under GNU Octave 7.3 (octave --no-gui --eval \\"addpath(''<repo>/data/nlvib''); ex05_reference\\" in NLvib''s EXAMPLES/05 folder): the example''s nonlinear modal analysis by harmonic balance as written (EPMC with its force scale fscl, H = 21, N = 1024, mode 1, phase on q2, log10 a -1.5 -> 1, ds = 0.01, started from the mode with q1 fixed), then at each log10 a of modes Newton on NLvib''s own HB_residual(..., ''NMA'') from the nearest continuation point of the first rise of a (|dX| < 1e-13 |X|)",\n');
fprintf(fid, '  "model_file": "data/models/nlvib/05_two_dof_tanh_friction_nm.toml",\n  "harmonics": %d,\n  "samples": %d,\n  "mode": 1,\n  "phase_dof": 1,\n  "start_fixed": [0],\n', H, N);
fprintf(fid, '  "state_order": "NLvib''s Psi: [Q0 (q1, q2), Qc1, Qs1, ..., Qc21, Qs21], q = a (Q0 + sum_k Qc_k cos k om t + Qs_k sin k om t), modal mass of all harmonics 1",\n');
fprintf(fid, '  "fixed_mode": {"omega": %.17g, "shape": [%.17g, %.17g]},\n', om, phi(1), phi(2));
fprintf(fid, '  "continuation_points": %d,\n  "continuation_seconds": %.3f,\n', columns(X_HB), t_nma);
fprintf(fid, '  "first_rise_end": {"log10_amplitude": %.17g, "omega": %.17g},\n', X_HB(end,rise), X_HB(end-2,rise));
fprintf(fid, '  "modes": [\n');
targets = [-1 -0.5 0 0.5];
for k = 1:numel(targets)
  [~, i0] = min(abs(X_HB(end,1:rise) - targets(k)));
  [Y, R, it] = newton_at(res, X_HB(1:end-1,i0), targets(k));
  printf('log10 a %g: residual %.2e after %d, om %.15g del %.6g\n', targets(k), norm(R), it, Y(end-1), Y(end));
  fprintf(fid, '    {"log10_amplitude": %.17g, "omega": %.17g, "damping_ratio": %.17g, "shape": [', targets(k), Y(end-1), Y(end));
  fprintf(fid, '%s', strjoin(arrayfun(@(v) sprintf('%.17g', v), Y(1:end-2)', 'UniformOutput', false), ', '));
  if k < numel(targets), fprintf(fid, ']},\n'); else, fprintf(fid, ']}\n'); end
end
fprintf(fid, '  ]\n}\n');
fclose(fid);
