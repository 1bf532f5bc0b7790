% The reference numbers of data/nlvib/06_reference.json. Run in NLvib's
% EXAMPLES/06_twoSprings_geometricNonlinearity folder (GNU Octave 7.3) with this folder on the path:
%   octave --no-gui --eval "addpath('<repo>/data/nlvib'); ex06_reference"
% NLvib example 06, its frequency response part at the excitation level 1e-3 (of the example's
% 3e-4 5e-4 1e-3 3e-3) exactly as its FRF loop runs it (H = 7, N = 4H + 1 = 29, Om 1.6 -> 0.8,
% ds = 0.005, Dscale from the linear response at om1), timed (continue_timed.m); then every turning point of Om and
% the peak of the q1 fundamental amplitude refined on NLvib's own HB_residual (extrema.m), Newton
% at fixed Om (newton_at.m), and the peak of the q2 fundamental amplitude refined likewise. Writes
% ex06_reference.txt and ex06_points.txt (report_reference.m), and ex06_q2_peak.txt.
addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
om1 = 1.13; om2 = 2; zt1 = 1e-3; zt2 = 5e-3;
M = eye(2); D = diag([2*zt1*om1 2*zt2*om2]); K = diag([om1^2 om2^2]);
p = [2 0; 1 1; 0 2; 3 0; 2 1; 1 2; 0 3];
E = [3*om1^2/2 om2^2/2; om2^2 om1^2; om1^2/2 3*om2^2/2; ...
    (om1^2+om2^2)/2*[1 0; 0 1; 1 0; 0 1]];
Fex1 = [1;1]*1e-3;
oscillator = System_with_PolynomialStiffnessNonlinearity(M,D,K,p,E,Fex1);
n = oscillator.n; H = 7; N = 4*H+1; Om_e = .8; Om_s = 1.6;
Q1 = (-Om_s^2*M + 1i*Om_s*D + K)\Fex1;
y0 = zeros((2*H+1)*length(Q1),1);
y0(length(Q1)+(1:2*length(Q1))) = [real(Q1);-imag(Q1)];
qscl = max(abs((-om1^2*M + 1i*om1*D + K)\Fex1));
ds = .005;
Sopt = struct('Dscale',[qscl*ones(size(y0));Om_s]);
res = @(X) HB_residual(X,oscillator,H,N,'FRF');
[X_HB, t_hb] = continue_timed(res, y0, Om_s, Om_e, ds, Sopt);
amp = @(X) sqrt(X(n+1).^2 + X(2*n+1).^2);
report_reference('ex06', res, amp, X_HB, t_hb, [0.9 1.12 1.4]);
amp2 = @(X) sqrt(X(n+2).^2 + X(2*n+2).^2);
a2 = arrayfun(@(k) amp2(X_HB(:,k)), 1:columns(X_HB));
[~, ip] = max(a2);
[~, Xp2] = extremum(res, amp2, X_HB(:,max(ip-1,1)), X_HB(:,min(ip+1,end)), 1);
printf('q2 peak amplitude %.12g at Om %.12g\n', amp2(Xp2), Xp2(end));
fid = fopen('ex06_q2_peak.txt','w');
fprintf(fid, '%.17g ', [Xp2(end); Xp2(1:end-1)]); fprintf(fid, '\n');
fclose(fid);
