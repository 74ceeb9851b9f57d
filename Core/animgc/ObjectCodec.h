// M-OPCA (thesis section 4.5.1): the objects of a block-isomorphic sequence
// tracked across its blocks, each coded once over all the frames it is in,
// static objects stored as one frame, small objects merged with their
// nearest object.
#pragma once

#include "animgc/RateControl.h"

namespace animgc
{

/// Encodes blocks (BlockSequenceBuilder's) with M-OPCA: every block stores
/// its connectivity, arrays and the placement of its connected components
/// (chunk OMAP); every coded object is a single-block file of its points
/// (PCA, the options' rate and targets applied per object) in chunk OBJS.
/// Errors are measured on the decoded file.
RateOutcome EncodeMergedObjects(const std::vector<Sequence>& blocks, const EncoderOptions& options,
  const RateTarget& target, const ProgressCallback& progress = {});

} // namespace animgc
