  fragColor = vec4(clamp(coloring(ch, pixel), 0.0, 1.0), 1.0);
