  fragColor = vec4(ch.count, ch.cls, ch.nu, ch.trap);
