  // the pass state: location 0 the deltas, 1 the raw channels (class + 2 marks a pixel to correct), 2 D and β²
  fragColor = state0;
  d_fragState1 = state1;
  d_fragState2 = state2;
