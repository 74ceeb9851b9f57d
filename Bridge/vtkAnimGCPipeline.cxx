#include "vtkAnimGCPipeline.h"

#include <vtkDataObject.h>
#include <vtkDataObjectTree.h>
#include <vtkDataObjectTreeIterator.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkPointSet.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkTable.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>

namespace animgc
{
namespace bridge
{

std::size_t DataTimeIndex(vtkDataObject* data, const std::vector<double>& times)
{
  if (times.empty() || !data->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()))
  {
    return 0;
  }
  return TimeIndex(times, data->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()));
}

bool CreateDataSetAndTableOutputs(vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  if (!input)
  {
    return false;
  }
  // A composite or structured input gives what FlattenInput makes of it.
  const char* type = vtkPolyData::SafeDownCast(input) ? "vtkPolyData" : "vtkUnstructuredGrid";
  if (auto* tree = vtkDataObjectTree::SafeDownCast(input))
  {
    type = "vtkPolyData";
    vtkSmartPointer<vtkDataObjectTreeIterator> it;
    it.TakeReference(tree->NewTreeIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (!vtkPolyData::SafeDownCast(it->GetCurrentDataObject()))
      {
        type = "vtkUnstructuredGrid";
      }
    }
  }
  vtkInformation* info = outputVector->GetInformationObject(0);
  vtkDataObject* output = vtkDataObject::GetData(info);
  if (!output || !output->IsA(type))
  {
    vtkSmartPointer<vtkDataObject> created;
    if (std::string(type) == "vtkPolyData")
    {
      created = vtkSmartPointer<vtkPolyData>::New();
    }
    else
    {
      created = vtkSmartPointer<vtkUnstructuredGrid>::New();
    }
    info->Set(vtkDataObject::DATA_OBJECT(), created);
  }
  for (int port = 1; port < outputVector->GetNumberOfInformationObjects(); ++port)
  {
    vtkInformation* tableInfo = outputVector->GetInformationObject(port);
    if (!vtkTable::GetData(tableInfo))
    {
      tableInfo->Set(vtkDataObject::DATA_OBJECT(), vtkSmartPointer<vtkTable>::New());
    }
  }
  return true;
}

void TimeStepSweep::Reset(std::vector<double> times)
{
  StepTimes = std::move(times);
  Current = 0;
  Detour = false;
  RetriedStep = static_cast<std::size_t>(-1);
}

void TimeStepSweep::RequestCurrent(vtkInformation* inputInfo) const
{
  if (!StepTimes.empty())
  {
    const std::size_t step = !Detour ? Current : Current + 1 < StepTimes.size() ? Current + 1 : Current - 1;
    inputInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(), StepTimes[step]);
  }
}

bool TimeStepSweep::Retry(vtkInformation* request)
{
  if (StepTimes.size() < 2 || Retried())
  {
    return false;
  }
  RetriedStep = Current;
  Detour = true;
  request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
  return true;
}

void TimeStepSweep::EndDetour(vtkInformation* request)
{
  Detour = false;
  request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
}

bool TimeStepSweep::Advance(vtkInformation* request)
{
  if (Current + 1 < NumberOfSteps())
  {
    ++Current;
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return true;
  }
  return false;
}

bool TimeStepSweep::ContinueForRequestedTime(vtkInformation* request, vtkInformation* outputInfo) const
{
  if (StepTimes.empty() || !outputInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    return false;
  }
  const double requested = outputInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
  if (TimeIndex(StepTimes, requested) == Current)
  {
    return false;
  }
  request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
  return true;
}

void TimeStepSweep::Stop(vtkInformation* request)
{
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  Current = 0;
  Detour = false;
  RetriedStep = static_cast<std::size_t>(-1);
}

void TimeStepSweep::Rewind(vtkInformation* request)
{
  Stop(request);
  request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
}

void ForwardRequestedTime(vtkInformation* outputInfo, vtkInformation* inputInfo)
{
  if (outputInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    inputInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(),
      outputInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()));
  }
}

std::vector<double> InputTimeSteps(vtkInformation* inputInfo)
{
  std::vector<double> times;
  if (inputInfo && inputInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const int n = inputInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    const double* values = inputInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    times.assign(values, values + n);
  }
  return times;
}

std::size_t TimeIndex(const std::vector<double>& times, double requested)
{
  if (times.empty())
  {
    return 0;
  }
  const auto after = std::upper_bound(times.begin(), times.end(), requested);
  return after == times.begin() ? 0 : static_cast<std::size_t>(after - times.begin() - 1);
}

void TemporalCache::Restart(vtkInformationVector** inputVector)
{
  Sweep.Reset(InputTimeSteps(inputVector[0]->GetInformationObject(0)));
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  Controller = controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr;
}

void TemporalCache::RequestUpdate(
  bool cached, vtkInformationVector** inputVector, vtkInformationVector* outputVector) const
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (!cached)
  {
    Sweep.RequestCurrent(inInfo);
  }
  else
  {
    ForwardRequestedTime(outputVector->GetInformationObject(0), inInfo);
  }
}

} // namespace bridge
} // namespace animgc
