  fragColor = vec4(clamp(shade(hit, r_position, dir), 0.0, 1.0), 1.0);
