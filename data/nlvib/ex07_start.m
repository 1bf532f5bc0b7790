function x0 = ex07_start(oscillator, H, dKfric, Om)
  % NLvib example 07's initial guess at Om: the linear system with the friction elements stuck.
  Q1 = (-Om^2*oscillator.M + 1i*Om*oscillator.D + oscillator.K + dKfric)\oscillator.Fex1;
  x0 = zeros((2*H+1)*length(Q1),1);
  x0(length(Q1)+(1:2*length(Q1))) = [real(Q1);-imag(Q1)];
end
