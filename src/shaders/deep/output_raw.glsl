  // raw channels of the perturbation pass; class + 2 marks a pixel the CPU must recompute
  fragColor = vec4(ch.count, ch.cls + (d_unreliable ? 2.0 : 0.0), ch.nu, ch.trap);
