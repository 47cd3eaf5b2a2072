# expect: unknown_section.yaml:2:1: unknown section 'simulaton': did you mean 'simulation'\?
simulaton: {time_step: 1e-4, end_time: 1}
