% The reference numbers of data/nlvib/08_reference.json and the beam's matrices beside
% data/models/nlvib/08_beam_friction.toml. Run in NLvib's EXAMPLES/08_beam_tanhDryFriction folder
% (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex08_reference"
% NLvib example 08 (simple), its harmonic balance part exactly (H = 7, N = 2^7, Om 370 -> 110 in
% sequential steps of 5), timed; then, on NLvib's own HB_residual, Newton at fixed Om
% (newton_at.m) for the solutions at five frequencies and for the peak of the tip's
% fundamental amplitude, located by golden section on Om. Writes the matrices as .npy
% (write_npy.m) and the numbers to ex08_reference.txt and ex08_points.txt.
addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
load('beam','M','D','K','Fex1','W','T_tip');
muN = 1.5; eps = 6e-7;
nonlinear_elements{1} = struct('type','tanhDryFriction',...
    'friction_limit_force',muN,'eps',eps,'force_direction',W);
beam = MechanicalSystem(M,D,K,nonlinear_elements,Fex1);
H = 7; N = 2^7; Om_s = 370; Om_e = 110; n = length(M);
x0 = zeros((2*H+1)*n,1);
ds = 5;
Sopt = struct('flag',0,'stepadapt',0,'Dscale',[1e-7*ones(size(x0));Om_s]);
res = @(X) HB_residual(X,beam,H,N,'FRF');
% Octave's optimset takes the solver's name, not a handle (the example's default options).
Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
t0 = tic;
X = solve_and_continue(x0,res,Om_s,Om_e,ds,Sopt,{},Solopt);
t_hb = toc(t0);
Om = X(end,:);
tip = @(X) sqrt((T_tip*X(n+(1:n))).^2 + (T_tip*X(2*n+(1:n))).^2);
a = arrayfun(@(k) tip(X(:,k)), 1:columns(X));
printf('points %d, HB continuation %.3f s, Om from %.6g to %.6g\n', numel(Om), t_hb, Om(1), Om(end));
printf('monotone in Om: %d\n', all(diff(Om) < 0));
% The peak: golden section on Om over the neighbours of the largest point, Newton at each Om.
[~, ip] = max(a);
lo = Om(min(ip+1,end)); hi = Om(max(ip-1,1)); phi = (sqrt(5)-1)/2;
Qp = X(1:end-1,ip);
f = @(om, Q) deal(tip([newton_at(res, Q, om); om]));
x1 = hi - phi*(hi-lo); x2 = lo + phi*(hi-lo);
Q1 = newton_at(res, Qp, x1); Q2 = newton_at(res, Qp, x2);
f1 = tip([Q1;x1]); f2 = tip([Q2;x2]);
while hi - lo > 1e-11*hi
  if f1 > f2
    hi = x2; x2 = x1; Q2 = Q1; f2 = f1; x1 = hi - phi*(hi-lo);
    Q1 = newton_at(res, Q2, x1); f1 = tip([Q1;x1]);
  else
    lo = x1; x1 = x2; Q1 = Q2; f1 = f2; x2 = lo + phi*(hi-lo);
    Q2 = newton_at(res, Q1, x2); f2 = tip([Q2;x2]);
  end
end
[Qp, Rp] = newton_at(res, Q1, x1);
printf('peak tip amplitude %.12g at Om %.12g (residual %.2e)\n', tip([Qp;x1]), x1, norm(Rp));
fid = fopen('ex08_reference.txt','w');
fprintf(fid, 'points %d\nseconds %.6f\npeak %.15g %.15g\n', numel(Om), t_hb, tip([Qp;x1]), x1);
fclose(fid);
targets = [130 180 230 280 350];
fid = fopen('ex08_points.txt','w');
fprintf(fid, '%.17g ', [x1; Qp]); fprintf(fid, '\n');
for om = targets
  [~, i0] = min(abs(Om - om));
  [Q, R, it] = newton_at(res, X(1:end-1,i0), om);
  printf('Om %g: residual %.2e after %d, tip amplitude %.12g\n', om, norm(R), it, tip([Q;om]));
  fprintf(fid, '%.17g ', [om; Q]); fprintf(fid, '\n');
end
fclose(fid);
write_npy('beam_M.npy', M); write_npy('beam_D.npy', D); write_npy('beam_K.npy', K);
write_npy('beam_Fex1.npy', Fex1); write_npy('beam_W.npy', W); write_npy('beam_T_tip.npy', T_tip);
