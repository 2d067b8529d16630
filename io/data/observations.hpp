// An identification's data, loaded after its spec is read: the file the spec names (CSV,
// or a dataset of an HDF5 file) or the synthesis it asks for (CVODES, under the true
// parameters). Reading a spec only says where the data are (spec::DataSource); this
// step reads or makes them and validates the whole problem with them.
#pragma once

#include <string>

#include "io/spec/identify_spec.hpp"

namespace attain::data {

// The spec's data into s.config.problem.data (times and values; the weights, form and
// noise model are the spec's), then the problem validated with them. InputError naming
// the data file and row, or the spec's file, line and key.
void load_data(spec::IdentifySpec& s);

// The spec read and its data loaded: what `attain identify` runs.
spec::IdentifySpec read_identify_study(const std::string& path, const ModelRegistry& registry);
// The same from a spec's text (a results file's copy), read as if it were at `path`.
spec::IdentifySpec read_identify_study_text(const std::string& path, std::string text, const ModelRegistry& registry);

// CSV with a header `t,<column names…>`: the observables' names, in order (`whose` says
// whose they are in the message: "model 'budworm'", "the spec's [observables]").
Observations read_observations_csv(const std::string& path, const std::vector<NamedQuantity>& columns,
                                   const std::string& whose);
void write_observations_csv(const std::string& path, const Observations& o, const std::vector<NamedQuantity>& columns);
// The same with the model's states as the columns.
Observations read_observations_csv(const std::string& path, const ModelInfo& info);
void write_observations_csv(const std::string& path, const Observations& o, const ModelInfo& info);

}  // namespace attain::data
