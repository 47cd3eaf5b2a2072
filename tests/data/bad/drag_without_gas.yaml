# expect: drag_without_gas.yaml:5:3: component .drag. \(ergun_wen_yu\): a drag closure needs a gas solver
simulation: {time_step: 2.08e-6 s, end_time: 0.001 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  drag: {type: ergun_wen_yu}
