granflow_add_plugin(lattice lattice.cpp)
