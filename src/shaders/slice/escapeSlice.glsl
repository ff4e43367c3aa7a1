// The escape loop of `fractal/escapeLoop` cut at s_first..s_end, taking the place of that chunk in a frame
// iterated in slices (`slice/state` declares the state). Slice ends are multiples of 32 below the cap, the
// unrolled loop's periodicity chunks, so every slice boundary falls where the one-draw loop also stands and
// the counts are the ones it gives. The last slice ends at f_iterations rounded up to such an end, so the
// state can continue to any higher limit; the output counts only escapes up to f_iterations.
  int escapedAt = 0;
  float escapedR2 = 0.0;
  bool finished = false;
#if F_PERIODICITY
  vec2 saved = z;
#if F_UNROLL
  int window = 1;
#else
  int window = 8;
#endif
  int since = 0;
#endif
  if (s_first > 0) {
    ivec2 texel = ivec2(gl_FragCoord.xy + s_stateOffset);
    vec4 a = texelFetch(s_state0, texel, 0);
    if (a.w == SLICE_ESCAPED) {
      escapedAt = int(a.z);
      escapedR2 = a.x;
    } else if (a.w == SLICE_FINISHED) {
      finished = true;
    } else {
      z = a.xy;
#if F_PERIODICITY
      vec4 b = texelFetch(s_state1, texel, 0);
      saved = b.xy;
      window = int(b.z);
      since = int(b.w);
#endif
    }
  }
  if (escapedAt == 0 && !finished) {
#if F_UNROLL
    for (int n = s_first; n < s_end;) {
      int chunkEnd = min(n + 32, s_end);
      for (; n < chunkEnd; n += 4) {
        vec2 z1 = ESCAPE_STEP(z);
        float r1 = dot(z1, z1);
        vec2 z2 = ESCAPE_STEP(z1);
        float r2 = dot(z2, z2);
        vec2 z3 = ESCAPE_STEP(z2);
        float r3 = dot(z3, z3);
        vec2 z4 = ESCAPE_STEP(z3);
        float r4 = dot(z4, z4);
        if (any(greaterThan(vec4(r1, r2, r3, r4), vec4(f_bailout2)))) {
          int k = r1 > f_bailout2 ? 1 : r2 > f_bailout2 ? 2 : r3 > f_bailout2 ? 3 : 4;
          escapedAt = n + k;
          escapedR2 = k == 1 ? r1 : k == 2 ? r2 : k == 3 ? r3 : r4;
          break;
        }
        z = z4;
      }
      if (escapedAt != 0) break;
#if F_PERIODICITY
      if (z == saved) {
        finished = true;
        break;
      }
      since++;
      if (since == window) { saved = z; since = 0; window *= 2; }
#endif
    }
#else
    for (int n = s_first + 1; n <= s_end; n++) {
      z = ESCAPE_STEP(z);
      float r2 = dot(z, z);
      if (r2 > f_bailout2) {
        escapedAt = n;
        escapedR2 = r2;
        break;
      }
#if F_PERIODICITY
      if (z == saved) {
        finished = true;
        break;
      }
      since++;
      if (since == window) { saved = z; since = 0; window *= 2; }
#endif
    }
#endif
  }
  if (escapedAt != 0) {
    s_out0 = vec4(escapedR2, 0.0, float(escapedAt), SLICE_ESCAPED);
    // the state runs to the limit rounded up to a slice end: an escape past the limit itself is at the limit
    if (escapedAt <= f_iterations) {
      ch.count = float(escapedAt);
      ch.cls = 0.0;
      ch.nu = float(escapedAt) - log(0.5 * log(escapedR2) / f_logBailout) / ESCAPE_LOG_POWER;
    }
  } else if (!finished) {
    s_out0 = vec4(z, 0.0, SLICE_RUNNING);
#if F_PERIODICITY
    s_out1 = vec4(saved, float(window), float(since));
#endif
  }
