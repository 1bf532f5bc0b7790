function [X_HB, t_hb] = continue_timed(res, y0, Om_s, Om_e, ds, Sopt)
  % NLvib's solve_and_continue of the residual res from y0 at Om_s to Om_e with step ds and
  % options Sopt, with the examples' default fsolve options (Octave's optimset takes the
  % solver's name, not a handle), timed: t_hb seconds.
  Solopt = optimset(optimset('fsolve'),'Display','off','Jacobian','on','MaxIter',50);
  t0 = tic;
  X_HB = solve_and_continue(y0,res,Om_s,Om_e,ds,Sopt,{},Solopt);
  t_hb = toc(t0);
end
