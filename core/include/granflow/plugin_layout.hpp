// The layout of the types a plugin and the core share, as the compiler laid
// them out: each one's size and alignment, in a fixed order.
//
// Why: the plugin API version catches a change someone remembered to bump;
// this catches the ones nobody did. A plugin compiled against another
// State, NeighborList or contact scratch (a field added to a header, the
// core rebuilt and the plugins not) would load and then read the wrong
// bytes. The plugin's descriptor carries this table
// as the plugin was compiled; the loader compares it with the core's own and
// refuses a plugin whose table differs, naming the first type that does.
//
// What it cannot see: a change that keeps every size (two fields swapped, a
// virtual function added). Those still need the API version bumped.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "granflow/checkpoint.hpp"
#include "granflow/component.hpp"
#include "granflow/contact_loop.hpp"
#include "granflow/contact_table.hpp"
#include "granflow/diagnostics.hpp"
#include "granflow/gas.hpp"
#include "granflow/neighbors.hpp"
#include "granflow/parameters.hpp"
#include "granflow/particles.hpp"
#include "granflow/registry.hpp"
#include "granflow/state.hpp"
#include "granflow/units.hpp"

namespace granflow::plugin_layout {

struct Entry {
  const char* type;
  std::uint32_t size;
  std::uint32_t align;
};

template <class T>
constexpr Entry entry(const char* name) {
  return {name, static_cast<std::uint32_t>(sizeof(T)), static_cast<std::uint32_t>(alignof(T))};
}

// Append to the end; a new entry changes the table's length, which the
// loader reports as its own mismatch.
inline constexpr std::array kTable{
    entry<State>("State"),
    entry<ParticleArrays>("ParticleArrays"),
    entry<SpeciesTable>("SpeciesTable"),
    entry<Species>("Species"),
    entry<ContactHistory>("ContactHistory"),
    entry<Wall>("Wall"),
    entry<GridSpec>("GridSpec"),
    entry<GridFields>("GridFields"),
    entry<IntegrationView>("IntegrationView"),
    entry<NeighborList>("NeighborList"),
    entry<NeighborList::Block>("NeighborList::Block"),
    entry<ContactScratch>("ContactScratch"),
    entry<ContactScratch::Batch>("ContactScratch::Batch"),
    entry<ContactScratch::Block>("ContactScratch::Block"),
    entry<ContactScratch::WallBlock>("ContactScratch::WallBlock"),
    entry<ContactKinematics>("ContactKinematics"),
    entry<ContactCoefficients>("ContactCoefficients"),
    entry<SpeciesExtremes>("SpeciesExtremes"),
    entry<Component>("Component"),
    entry<RunSettings>("RunSettings"),
    entry<RunContext>("RunContext"),
    entry<BuildContext>("BuildContext"),
    entry<StepLimit>("StepLimit"),
    entry<ResourcePlan>("ResourcePlan"),
    entry<GasFieldIds>("GasFieldIds"),
    entry<CellWeights>("CellWeights"),
    entry<DragInput>("DragInput"),
    entry<GasBoundary>("GasBoundary"),
    entry<GasCoupling>("GasCoupling"),
    entry<ParamSpec>("ParamSpec"),
    entry<ParamSchema>("ParamSchema"),
    entry<ParamValue>("ParamValue"),
    entry<Parameters>("Parameters"),
    entry<Registrar>("Registrar"),
    entry<Diagnostics>("Diagnostics"),
    entry<CheckpointValue>("CheckpointValue"),
    entry<Quantity>("Quantity"),
    // The standard library's choices (its ABI flags) for what crosses too.
    // Only types that cross: Eigen's 4-vectors would differ between -march
    // levels, but no shared type holds one, so they are not listed.
    entry<std::string>("std::string"),
    entry<std::vector<double>>("std::vector<double>"),
    entry<std::shared_ptr<int>>("std::shared_ptr"),
    entry<std::function<void()>>("std::function"),
    entry<Eigen::Vector3d>("Eigen::Vector3d"),
    entry<ContactScratch::PageBatch>("ContactScratch::PageBatch"),
};

}  // namespace granflow::plugin_layout
