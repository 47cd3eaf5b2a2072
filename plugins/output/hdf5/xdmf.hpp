// The XDMF 3 sidecar of the hdf5 writer (hdf5.cpp): the text that lets
// ParaView open the .h5 as particles and gas grid, naming each dataset the
// writer wrote (the .h5's layout is described in hdf5.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <granflow/state.hpp>

namespace granflow::hdf5_output {

// A snapshot in the .h5: /snapshots/<name>/ (and /grid/<name>/ when it has the gas fields).
struct SnapshotRecord {
  std::string name;
  double time;
  std::size_t n;  // particles
  bool grid;
};

// HDF5 link names may not hold '/' (a path separator) nor be "."; instance names are free text.
std::string link_name(std::string s);

// The sidecar of `h5_file` (its name, as the .xmf beside it refers to it):
// a temporal collection "particles" (a Polyvertex grid per snapshot:
// position as geometry, the other written `fields` as point attributes) and,
// when `grid` is given, a temporal collection "gas" (a 3DCoRectMesh per
// snapshot with the fields, as cell attributes; a 2D (x, z) grid is a mesh
// one cell deep in y).
std::string xdmf_text(const std::string& h5_file, const std::vector<SnapshotRecord>& snapshots,
                      const std::vector<std::string>& fields, const GridFields* grid);

}  // namespace granflow::hdf5_output
