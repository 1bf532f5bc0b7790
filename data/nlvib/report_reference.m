function report_reference(tag, res, amps, X_HB, t_hb, targets)
  % The reference numbers of a continuation X_HB (one point per column, Om last) on the
  % residual res: every turning point of Om and the peak of amps (one amplitude function, or a
  % cell array of them: a peak each; extrema.m), and the solutions at the frequencies `targets`
  % by Newton from the nearest continuation point (newton_at.m).
  % Prints them and writes <tag>_reference.txt (points, seconds t_hb, the peaks, turning points)
  % and <tag>_points.txt (Om and the state of the peaks, the turning points and the solutions,
  % one per line).
  if ~iscell(amps), amps = {amps}; end
  amp = amps{1};
  [Xp, fold_X] = extrema(res, amp, X_HB);
  for j = 2:numel(amps), Xp(:,j) = extrema(res, amps{j}, X_HB); end
  Om = X_HB(end,:);
  printf('points %d, HB continuation %.3f s\n', numel(Om), t_hb);
  for j = 1:numel(amps), printf('peak amplitude %.12g at Om %.12g\n', amps{j}(Xp(:,j)), Xp(end,j)); end
  for k = 1:columns(fold_X), printf('fold Om %.12g amplitude %.12g\n', fold_X(end,k), amp(fold_X(:,k))); end
  fid = fopen([tag '_reference.txt'],'w');
  fprintf(fid, 'points %d\nseconds %.6f\n', numel(Om), t_hb);
  for j = 1:numel(amps), fprintf(fid, 'peak %.15g %.15g\n', amps{j}(Xp(:,j)), Xp(end,j)); end
  for k = 1:columns(fold_X), fprintf(fid, 'fold %.15g %.15g\n', fold_X(end,k), amp(fold_X(:,k))); end
  fclose(fid);
  fid = fopen([tag '_points.txt'],'w');
  for j = 1:numel(amps), fprintf(fid, '%.17g ', [Xp(end,j); Xp(1:end-1,j)]); fprintf(fid, '\n'); end
  for k = 1:columns(fold_X), fprintf(fid, '%.17g ', [fold_X(end,k); fold_X(1:end-1,k)]); fprintf(fid, '\n'); end
  for om = targets
    [~, i0] = min(abs(Om - om));
    [Q, R, it] = newton_at(res, X_HB(1:end-1,i0), om);
    printf('Om %g: residual %.2e after %d, amplitude %.12g\n', om, norm(R), it, amp([Q;om]));
    fprintf(fid, '%.17g ', [om; Q]); fprintf(fid, '\n');
  end
  fclose(fid);
end
