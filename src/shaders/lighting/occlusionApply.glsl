  occlusion = ambientOcclusion(p, n);
