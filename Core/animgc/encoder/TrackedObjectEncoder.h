// M-OPCA and G-PCA, the encoders of whole block-isomorphic sequences.
// M-OPCA (thesis section 4.5.1): the objects of a block-isomorphic sequence
// tracked across its blocks, each coded once over all the frames it is in,
// static objects stored as one frame, small objects merged with their
// nearest object.
#pragma once

#include "animgc/Progress.h"
#include "animgc/encoder/RateControl.h"

namespace animgc
{

/// Encodes blocks (BlockSequenceBuilder's) with M-OPCA: every block stores
/// its connectivity, arrays and the placement of its connected components
/// (chunk OMAP); every coded object is a single-block file of its points
/// (PCA, the options' rate and targets applied per object) in chunk OBJS.
/// Errors are measured on the decoded file.
RateOutcome EncodeMergedObjects(const std::vector<Sequence>& blocks, const EncoderOptions& options,
  const RateTarget& target, const ProgressCallback& progress = {});

/// G-PCA (thesis section 4.6), the baseline: one PCA over all frames with
/// every frame's points padded by zero rows to the largest block's count;
/// the same layout as M-OPCA with one object that holds point p at row p.
RateOutcome EncodePaddedGlobal(const std::vector<Sequence>& blocks, const EncoderOptions& options,
  const RateTarget& target, const ProgressCallback& progress = {});

} // namespace animgc
