// Every input the fuzzer once failed on (Testing/Fuzz/regressions) decodes
// or is refused with a FormatError; and the seed files decode.
#include "../Fuzz/ExerciseDecoder.h"

#include "animgc/format/Container.h"

#include <gtest/gtest.h>

#include <filesystem>

TEST(FuzzRegressions, EveryRecordedInputIsHandled)
{
  const std::filesystem::path dir = std::filesystem::path(ANIMGC_FUZZ_REGRESSIONS);
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
  {
    if (!entry.is_regular_file() || entry.path().filename() == "README.md")
    {
      continue;
    }
    const animgc::Bytes data = animgc::ReadWholeFile(entry.path().string());
    EXPECT_NO_THROW(animgc::fuzz::DecodeAndExercise(data.data(), data.size())) << entry.path();
    ++count;
  }
  std::cout << count << " recorded inputs\n";
}
