// Which C3D parameters our writer owns (it derives them from the capture)
// and which it carries through from the source file unchanged. The reader
// collects the carried ones; the writer writes them back beside its own.
#pragma once

#include <string>
#include <vector>

#include "io/c3d_parameters.hpp"
#include "mocaplabel/io/capture.hpp"

namespace mocaplabel::io {

// Our own group: the labeling's confidence and who wrote the file.
inline const char* const kOwnGroup = "MOCAPLABEL";

// True for a parameter the writer derives from the capture: the point counts,
// scale, rate, units, labels and screen axes; the frame range; every ANALOG
// parameter (analog samples are not carried, so their description would lie);
// FORCE_PLATFORM (its channels are analog ones); our own group.
bool c3d_owned(const std::string& group, const std::string& name);

// The parameters of `params` the writer does not own, values as Intel bytes.
// `labels` are the file's point labels: a POINT string list all of whose
// entries are among them is marked names_points.
std::vector<C3dCarriedParameter> carried_parameters(const C3dParameters& params,
                                                    const std::vector<std::string>& labels);

}  // namespace mocaplabel::io
