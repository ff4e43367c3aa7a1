  // the pass state back in place (state 1 holds the raw channels; class + 2 marks a pixel to correct), and
  // the pixel counted while it still iterates
  d_state0[k] = state.s0;
  d_state1[k] = state.s1;
  d_state2[k] = state.s2;
  if (state.s1.x < -1.5) { atomicAdd(&d_running, 1u); }
#if D_KEEP
  // the checkpoint a raise of the limit continues from
  d_kept[3u * k] = d_keep0;
  d_kept[3u * k + 1u] = d_keep1;
  d_kept[3u * k + 2u] = d_keep2;
#endif
