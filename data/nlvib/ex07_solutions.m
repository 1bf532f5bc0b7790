% The solutions of data/nlvib/07_solutions.json: NLvib example 07's solutions at fixed Om on the
% low-frequency leg (Om 0.5 to 0.8; above, the linear start is too far for Newton), each by
% Newton on NLvib's own HB_residual (newton_at.m) from the example's linear start at that Om
% (ex07_start.m). Run in NLvib's EXAMPLES/07_multiDOFoscillator_multipleNonlinearities folder
% (GNU Octave 7.3):
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex07_solutions"
% Writes ex07_solutions.txt (Om and the state, one per line).
[oscillator, H, N, dKfric] = ex07_system();
n = oscillator.n;
res = @(X) HB_residual(X,oscillator,H,N,'FRF');
fid = fopen('ex07_solutions.txt','w');
for Om = [0.5 0.6 0.7 0.8]
  x0 = ex07_start(oscillator, H, dKfric, Om);
  [Q, R, it] = newton_at(res, x0, Om);
  printf('Om %g: residual %.2e after %d, x2 amplitude %.12g\n', Om, norm(R), it, ...
         sqrt(Q(n+2)^2 + Q(2*n+2)^2));
  fprintf(fid, '%.17g ', [Om; Q]); fprintf(fid, '\n');
end
fclose(fid);
