# expect: hdf5_file_in_folder.yaml:7:11: parameter 'file' of component 'h5' \(hdf5\): 'out/p.h5' is not a plain file name inside the output folder \(no folders\)
simulation: {time_step: 1e-4 s, end_time: 0.01 s, output: never-created}
species: {glass: {density: 2525 kg/m^3}}
components:
  h5:
    type: hdf5
    file: out/p.h5
