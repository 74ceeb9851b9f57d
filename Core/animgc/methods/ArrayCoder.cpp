#include "animgc/methods/ArrayCoder.h"

#include "animgc/Errors.h"
#include "animgc/methods/MethodTable.h"

namespace animgc
{

namespace
{
std::vector<std::unique_ptr<ArrayCoder>>& ArrayCoderRegistry()
{
  static std::vector<std::unique_ptr<ArrayCoder>> coders = BuiltInArrayCoders();
  return coders;
}
}

std::vector<const ArrayCoder*> ArrayCoders()
{
  std::vector<const ArrayCoder*> coders;
  for (const auto& c : ArrayCoderRegistry())
  {
    coders.push_back(c.get());
  }
  return coders;
}

const ArrayCoder* ArrayCoderOfChunk(const std::string& type)
{
  for (const auto& c : ArrayCoderRegistry())
  {
    if (type == c->ChunkType())
    {
      return c.get();
    }
  }
  return nullptr;
}

void RegisterArrayCoder(std::unique_ptr<ArrayCoder> coder)
{
  for (const auto& c : ArrayCoderRegistry())
  {
    if (std::string(c->ChunkType()) == coder->ChunkType() || std::string(c->Name()) == coder->Name())
    {
      throw InputError(std::string("an array coder with the chunk or name of ") + coder->Name() + " exists");
    }
  }
  ArrayCoderRegistry().push_back(std::move(coder));
}

} // namespace animgc
