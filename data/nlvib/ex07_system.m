function [oscillator, H, N, dKfric] = ex07_system()
  % NLvib example 07's system exactly (EXAMPLES/07_multiDOFoscillator_multipleNonlinearities):
  % a chain of three masses, two elastic dry friction elements (k = 20, muN = 1), two cubic
  % springs and a unilateral spring; H = 7, N = 2^10; dKfric the sticking friction's stiffness
  % that NLvib's linear start adds.
  addpath('../../SRC'); addpath('../../SRC/MechanicalSystems');
  mi = [1 1 1]; ki = [1 1 1 1]; di = .02*ki; Fex1 = [0;1;0];
  knl = 20; muN = 1;
  W1 = [1;0;0]; W2 = [-1;1;0];
  nonlinear_elements{1} = struct('type','elasticDryFriction','stiffness',knl, ...
      'friction_limit_force',muN,'ishysteretic',true,'force_direction',W1);
  nonlinear_elements{2} = struct('type','elasticDryFriction','stiffness',knl, ...
      'friction_limit_force',muN,'ishysteretic',true,'force_direction',W2);
  dKfric = knl*(W1*W1'+W2*W2');
  nonlinear_elements{3} = struct('type','cubicSpring','stiffness',1.,'force_direction',[0;1;0]);
  nonlinear_elements{4} = struct('type','cubicSpring','stiffness',1.,'force_direction',[0;-1;1]);
  nonlinear_elements{5} = struct('type','unilateralSpring','stiffness',1.,'gap',.25, ...
      'force_direction',[0;0;1]);
  oscillator = ChainOfOscillators(mi,di,ki,nonlinear_elements,Fex1);
  H = 7; N = 2^10;
end
