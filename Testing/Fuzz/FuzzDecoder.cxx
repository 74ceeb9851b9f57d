// libFuzzer target over the Core decoder: the container, every chunk type
// and every codec, then what a reader does with a decoded file. Any input
// must end in a FormatError or a clean decode: never a crash, an
// out-of-bounds access or an unbounded allocation.
#include "ExerciseDecoder.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  animgc::fuzz::DecodeAndExercise(data, size);
  return 0;
}
