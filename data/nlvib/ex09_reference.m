% The reference numbers of data/nlvib/09_reference.json and the beam's matrices beside
% data/models/nlvib/09_beam_cubic_nm.toml. Run in NLvib's EXAMPLES/09_beam_cubicSpring_NM folder
% (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex09_reference"
% NLvib example 09 (beam_cubicSpring_NM1.m), its nonlinear modal analysis exactly (a clamped-free
% Euler-Bernoulli beam of 20 nodes, 38 DOFs, a cubic spring 6e9 on the tip's translation; EPMC by
% HB_residual 'NMA', H = 5, N = 4H + 1 = 21, mode 1, phase on the tip's translation, log10 a from
% -5 to -3, ds = 0.6 and the example's Dscale and fscl), timed; then at log10 a = -4.5, -4, -3.75
% and -3.5 Newton on NLvib's own residual from the nearest continuation point of the backbone's
% first rise of a (up to its first turn, where the loops of an internal resonance begin and one
% amplitude has several modes; newton_at.m).
% Writes 09_reference.json and the matrices beam09_M.npy, beam09_K.npy (write_npy.m).
addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
len = .7; height = .014; thickness = .014; E = 2.05e11; rho = 7800; BCs = 'clamped-free';
n_nodes = 20;
beam = FE_EulerBernoulliBeam(len,height,thickness,E,rho,BCs,n_nodes);
inode = n_nodes; dir = 'trans'; knl = 6e9;
add_nonlinear_attachment(beam,inode,dir,'cubicSpring','stiffness',knl);
n = beam.n;
[PHI_lin,OM2] = eig(beam.K,beam.M);
om_lin = sqrt(diag(OM2));
[om_lin,ind] = sort(om_lin); PHI_lin = PHI_lin(:,ind);
H = 5; N = 4*H+1; imod = 1; log10a_s = -5; log10a_e = -3; inorm = n-1;
om = om_lin(imod); phi = PHI_lin(:,imod);
Psi = zeros((2*H+1)*n,1); Psi(n+(1:n)) = phi;
x0 = [Psi;om;0];
qscl = max(abs(Psi));
ds = .6;
Sopt = struct('Dscale',[qscl*1e-2*ones(size(x0,1)-2,1);om;1e0;1e0],'dynamicDscale',1);
fscl = mean(abs(beam.K*phi));
res = @(X) HB_residual(X,beam,H,N,'NMA',inorm,fscl);
Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
t0 = tic;
X_HB = solve_and_continue(x0,res,log10a_s,log10a_e,ds,Sopt,{},Solopt);
t_nma = toc(t0);
w = beam.nonlinear_elements{1}.force_direction;
printf('n %d, spring on DOF %d, om_lin(1) %.15g\n', n, find(w), om_lin(1));
printf('points %d, NMA continuation %.3f s, log10 a up to %.6g\n', columns(X_HB), t_nma, X_HB(end,end));
write_npy('beam09_M.npy', beam.M); write_npy('beam09_K.npy', beam.K);
fid = fopen('09_reference.json','w');
fprintf(fid, '{\n  "source": "NLvib example 09 (EXAMPLES/09_beam_cubicSpring_NM, M. Krack and J. Gross, GPL-3) at commit 69598c5 of github.com/maltekrack/NLvib",\n');
fprintf(fid, '  "how": "data/nlvib/ex09_reference.m under GNU Octave 7.3 (octave --no-gui --eval \\"addpath(''<repo>/data/nlvib''); ex09_reference\\" in NLvib''s EXAMPLES/09 folder): the example''s nonlinear modal analysis as written (EPMC, H = 5, N = 21, mode 1, phase on the tip translation, log10 a -5 -> -3), then at each log10 a of modes Newton on NLvib''s own HB_residual(..., ''NMA'') from the nearest continuation point of the first rise of a, before first_turn where the loops of an internal resonance begin (|dX| < 1e-13 |X|); the matrices M and K of its FE_EulerBernoulliBeam to beam09_M.npy and beam09_K.npy",\n');
fprintf(fid, '  "model_file": "data/models/nlvib/09_beam_cubic_nm.toml",\n  "harmonics": 5,\n  "samples": 21,\n  "mode": 1,\n  "phase_dof": %d,\n', inorm - 1);
fprintf(fid, '  "linear_omega": %.17g,\n', om_lin(1));
fprintf(fid, '  "state_order": "NLvib''s Psi: [Q0 (38 DOFs), Qc1, Qs1, ..., Qc5, Qs5], q = a (Q0 + sum_k Qc_k cos k om t + Qs_k sin k om t), modal mass of all harmonics 1",\n');
fprintf(fid, '  "continuation_points": %d,\n  "continuation_seconds": %.3f,\n', columns(X_HB), t_nma);
rise = find(diff(X_HB(end,:)) < 0, 1);
printf('first turn of log10 a at %.9g (om %.9g)\n', X_HB(end,rise), X_HB(end-2,rise));
fprintf(fid, '  "first_turn": {"log10_amplitude": %.17g, "omega": %.17g},\n', X_HB(end,rise), X_HB(end-2,rise));
targets = [-4.5 -4 -3.75 -3.5];
write_modes(fid, res, X_HB, rise, targets);
fclose(fid);
