% The reference numbers of data/nlvib/03_reference.json. Run in NLvib's
% EXAMPLES/03_twoDOFoscillator_unilateralSpring folder (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex03_reference"
% It prints the numbers and writes them to ex03_reference.txt (peak, turning points),
% ex03_extrema.txt and ex03_points.txt (Om and the state of the peak, the turning points and the
% solutions at fixed Om, one per line).
% NLvib example 03, its harmonic balance part exactly (H = 21, N = 2^10, Om 0.8 -> 0.5),
% then every turning point of Om and the peak of the x2 fundamental amplitude refined on
% NLvib's own HB_residual (extrema.m), and Newton at fixed Om (newton_at.m).
addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
mi = [1 1]; ki = [0 1 1]; di = .03*ki; Fex1 = [0;.1];
nonlinear_elements = struct('type','unilateralSpring','stiffness',1e2,'gap',1,'force_direction',[1;0]);
oscillator = ChainOfOscillators(mi,di,ki,nonlinear_elements,Fex1);
n = oscillator.n; H = 21; N = 2^10; Om_e = .5; Om_s = .8;
Q1 = (-Om_s^2*oscillator.M + 1i*Om_s*oscillator.D + oscillator.K)\Fex1;
y0 = zeros((2*H+1)*length(Q1),1);
y0(length(Q1)+(1:2*length(Q1))) = [real(Q1);-imag(Q1)];
ds = .0085;
Sopt = struct('Dscale',[1e-0*ones(size(y0));Om_s]);
res = @(X) HB_residual(X,oscillator,H,N,'FRF');
t0 = tic;
% Octave's optimset takes the solver's name, not a handle (the example's default options).
Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
[X_HB,Solinfo_HB] = solve_and_continue(y0,res,Om_s,Om_e,ds,Sopt,{},Solopt);
t_hb = toc(t0);
Om = X_HB(end,:);
amp = @(X) sqrt(X(n+2).^2 + X(2*n+2).^2);
a = sqrt(X_HB(n+2,:).^2 + X_HB(2*n+2,:).^2);
[Xp, fold_X] = extrema(res, amp, X_HB);
folds = fold_X(end,:); fold_amp = arrayfun(@(k) amp(fold_X(:,k)), 1:columns(fold_X));
printf('points %d, HB continuation %.3f s\n', numel(Om), t_hb);
printf('peak amplitude %.12g at Om %.12g\n', amp(Xp), Xp(end));
for k = 1:numel(folds), printf('fold Om %.12g amplitude %.12g\n', folds(k), fold_amp(k)); end
fid = fopen('ex03_reference.txt','w');
fprintf(fid, 'points %d\nseconds %.6f\npeak %.15g %.15g\n', numel(Om), t_hb, amp(Xp), Xp(end));
for k = 1:numel(folds), fprintf(fid, 'fold %.15g %.15g\n', folds(k), fold_amp(k)); end
fclose(fid);
save('-ascii', 'ex03_curve.txt', 'X_HB');
% Solutions at fixed Om on each part of the curve, by Newton on NLvib's residual from the
% continuation points that bracket Om.
targets = [0.7 8; 0.7 24; 0.74 32; 0.6 123];
fid = fopen('ex03_points.txt','w');
for k = 1:rows(targets)
  Omk = targets(k,1); i0 = targets(k,2);
  % the bracket of Om among points i0-4..i0+4
  best = i0;
  for i = max(i0-4,1):min(i0+4,columns(X_HB)-1)
    if (Om(i)-Omk)*(Om(i+1)-Omk) <= 0, best = i; break; end
  end
  w = (Omk - Om(best))/(Om(best+1) - Om(best));
  Q = (1-w)*X_HB(1:end-1,best) + w*X_HB(1:end-1,best+1);
  [Q, R, it] = newton_at(res, Q, Omk);
  printf('Om %.3f: residual %.2e after %d, x2 amplitude %.12g\n', Omk, norm(R), it, amp([Q;Omk]));
  fprintf(fid, '%.17g ', [Omk; Q]); fprintf(fid, '\n');
end
fclose(fid);
fid = fopen('ex03_extrema.txt','w');
fprintf(fid, '%.17g ', [Xp(end); Xp(1:end-1)]); fprintf(fid, '\n');
for k = 1:columns(fold_X), fprintf(fid, '%.17g ', [fold_X(end,k); fold_X(1:end-1,k)]); fprintf(fid, '\n'); end
fclose(fid);
