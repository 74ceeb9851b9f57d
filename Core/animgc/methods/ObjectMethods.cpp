// M-OPCA (thesis 4.5.1) and G-PCA (4.6) as geometry methods: their
// geometry spans the blocks (OMAP per block, OBJS once), so a block has
// none of its own; encoder/TrackedObjectEncoder codes the objects with the
// per-block methods.
#include "animgc/methods/GeometryMethod.h"

#include "animgc/Errors.h"

namespace animgc
{

namespace
{
class NoBlockGeometry final : public BlockDecoder
{
public:
  bool Read(const Chunk&, std::uint64_t, const FileHeader&, const Topology*, DecodedGeometry&) override { return false; }
};

class ObjectMethod final : public GeometryMethod
{
public:
  explicit ObjectMethod(Method id)
    : Number(id)
  {
  }
  Method Id() const override { return Number; }
  const char* Name() const override { return Number == Method::MOPCA ? "M-OPCA" : "G-PCA"; }
  MethodTraits Traits() const override
  {
    MethodTraits t;
    t.SpansBlocks = true;
    return t;
  }
  std::vector<std::string> ChunkTypes() const override { return { chunk::ObjectMap, chunk::Objects }; }
  std::unique_ptr<BlockAnalysis> Analyse(const Sequence&, const EncoderOptions&, const ProgressCallback&) const override
  {
    throw InputError(std::string(Name()) + " codes a whole sequence of blocks (EncodeBlocksToTarget)");
  }
  std::unique_ptr<BlockDecoder> Decoder() const override { return std::make_unique<NoBlockGeometry>(); }

private:
  Method Number;
};
}

std::unique_ptr<GeometryMethod> MakeObjectMethod(Method id)
{
  return std::make_unique<ObjectMethod>(id);
}

} // namespace animgc
