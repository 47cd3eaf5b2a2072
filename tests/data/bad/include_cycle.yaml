# expect: include_cycle.yaml:2:10: include cycle: include_cycle.yaml -> include_cycle.yaml
include: include_cycle.yaml
