  // [distance (-1 for a miss), steps, status (0 hit, 1 miss, 2 out of steps), orbit trap]
  fragColor = vec4(hit.status == RAY_MISS ? -1.0 : hit.t, hit.steps, float(hit.status), hit.orbit.trap);
