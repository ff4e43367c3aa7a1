  // the pass state: location 0 the deltas, 1 the raw channels (class + 2 marks a pixel to correct), 2 D and β²
  fragColor = state0;
  d_fragState1 = state1;
  d_fragState2 = state2;
#if D_KEEP
  // 3–5 the checkpoint a raise of the limit continues from
  d_fragState3 = d_keep0;
  d_fragState4 = d_keep1;
  d_fragState5 = d_keep2;
#endif
