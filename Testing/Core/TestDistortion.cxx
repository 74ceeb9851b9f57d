// ComputeDistortion against the plain reference implementation of the
// chapter-5 metrics (Testing/Python/reference_metrics.py), whose values for
// this case are in Testing/Python/data/distortion_reference.tsv
// (make_distortion_reference.py builds the same case and writes them).
#include "TestSupport.h"

#include "animgc/metrics/Distortion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>

using namespace animgc;

namespace
{
constexpr int NX = 7, NY = 6, NF = 9, FieldFrame = 4;

/// The case of make_distortion_reference.py: original and reconstruction.
void ReferenceCase(Eigen::MatrixXd& original, Eigen::MatrixXd& reconstructed)
{
  original.resize(NX * NY, 3 * NF);
  reconstructed.resize(NX * NY, 3 * NF);
  for (int f = 0; f < NF; ++f)
  {
    const double t = 0.4 * f;
    for (int v = 0; v < NX * NY; ++v)
    {
      const double x = static_cast<double>(v % NX) / (NX - 1), y = static_cast<double>(v / NX) / (NY - 1);
      Eigen::RowVector3d p(
        x + 0.05 * std::sin(2 * y + t), y, 0.3 * std::sin(3 * x - t) * std::cos(2 * y + 0.5 * t));
      if (f > 0 && v == 0)
      {
        p = original.block<1, 3>(0, 0);
      }
      original.block<1, 3>(v, 3 * f) = p;
      const double smooth = 0.01 * std::sin(5 * p[0] + 0.7 * f);
      const double weights[3] = { 0.3, 1.0, 0.6 };
      for (int k = 0; k < 3; ++k)
      {
        reconstructed(v, 3 * f + k) = p[k] + 0.004 * std::sin(1.7 * v + 2.3 * k + 0.9 * f) + smooth * weights[k];
      }
    }
  }
}

std::map<std::string, double> ReadReference()
{
  std::ifstream in(ANIMGC_DISTORTION_REFERENCE);
  std::map<std::string, double> values;
  std::string line;
  while (std::getline(in, line))
  {
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    std::istringstream fields(line);
    std::string name, value;
    std::getline(fields, name, '\t');
    std::getline(fields, value);
    values[name] = std::stod(value);
  }
  return values;
}

void ExpectNear(double got, double expected, const std::string& name)
{
  EXPECT_NEAR(got, expected, 1e-9 * std::max(std::abs(expected), 1e-12)) << name;
}

class DistortionReference : public ::testing::Test
{
protected:
  void SetUp() override
  {
    Reference = ReadReference();
    ASSERT_GT(Reference.size(), 200u) << "cannot read " << ANIMGC_DISTORTION_REFERENCE;
    Eigen::MatrixXd original, reconstructed;
    ReferenceCase(original, reconstructed);
    DistortionOptions options;
    options.ComputeAHD = true;
    Report = ComputeDistortion(original, reconstructed, BuildMeshGraph(test::GridTriangles(NX, NY), NX * NY), options);
  }
  /// Each (name in the reference file, value computed here).
  void ExpectGlobals(std::initializer_list<std::pair<const char*, double>> values)
  {
    for (const auto& [name, value] : values)
    {
      ASSERT_EQ(Reference.count(name), 1u) << name;
      ExpectNear(value, Reference[name], name);
    }
  }
  void ExpectField(const std::string& name, const Eigen::MatrixXd& field)
  {
    for (int v = 0; v < NX * NY; ++v)
    {
      const std::string key = name + "[" + std::to_string(v) + "]";
      ASSERT_EQ(Reference.count(key), 1u) << key;
      ExpectNear(field(v, FieldFrame), Reference[key], key);
    }
  }
  std::map<std::string, double> Reference;
  DistortionReport Report;
};
}

TEST_F(DistortionReference, StedMatchesTheReference)
{
  ExpectGlobals({ { "STED", Report.STED }, { "STEDSpatial", Report.STEDSpatial }, { "STEDTemporal", Report.STEDTemporal } });
  ExpectField("STEDSpatial", Report.STEDSpatialField);
  ExpectField("STEDTemporal", Report.STEDTemporalField);
}

TEST_F(DistortionReference, DmpdMatchesTheReference)
{
  ExpectGlobals({ { "DMPD", Report.DMPD }, { "SWSPD", Report.SWSPD }, { "SPPD", Report.SPPD }, { "APD", Report.APD } });
  ExpectField("DMPDRoughness", Report.DMPDRoughnessField);
  ExpectField("DMPDSpeed", Report.DMPDSpeedField);
  ExpectField("DMPDAngle", Report.DMPDAngleField);
}

TEST_F(DistortionReference, AistedKgAndHausdorffMatchTheReference)
{
  ExpectGlobals({ { "AISTED", Report.AISTED }, { "MEESpatial", Report.MEESpatial },
    { "MEETemporal", Report.MEETemporal }, { "AISTEDWeight", Report.AistedWeight }, { "KGError", Report.KGError },
    { "KGErrorTemporalMean", Report.KGErrorTemporalMean }, { "ARMS", Report.ARMS }, { "MSE", Report.MSE },
    { "SNR", Report.SNR }, { "MaxError", Report.MaxError }, { "AHD", Report.AHD } });
  ExpectField("AISTEDSpatial", Report.AISTEDSpatialField);
}
