  // the pass state: location 0 the deltas, location 1 the raw channels (class + 2 marks a pixel to correct)
  fragColor = state0;
  d_fragState = state1;
