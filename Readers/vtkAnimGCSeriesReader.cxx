#include "vtkAnimGCSeriesReader.h"

#include "vtkAnimGCPipeline.h"

#include "animgc/parallel/Threads.h"

#include <vtkCommand.h>
#include <vtkDataObjectTypes.h>
#include <vtkExecutive.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkXMLGenericDataObjectReader.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

vtkStandardNewMacro(vtkAnimGCSeriesReader);

namespace
{
/// Keeps a reader's error messages (in its thread) instead of sending them to the output window.
class ErrorKeeper : public vtkCommand
{
public:
  static ErrorKeeper* New() { return new ErrorKeeper; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    if (Text.empty() && data)
    {
      Text = static_cast<const char*>(data);
    }
  }
  std::string Text;
};
}

struct vtkAnimGCSeriesReader::Internals
{
  std::vector<std::string> Files;
  std::vector<double> Times;
  std::map<std::size_t, vtkSmartPointer<vtkDataObject>> Window; // steps read ahead
  std::atomic<vtkIdType> FilesRead{ 0 };

  std::vector<double> Steps() const
  {
    if (Times.size() == Files.size())
    {
      return Times;
    }
    std::vector<double> steps(Files.size());
    for (std::size_t k = 0; k < steps.size(); ++k)
    {
      steps[k] = static_cast<double>(k);
    }
    return steps;
  }
};

vtkAnimGCSeriesReader::vtkAnimGCSeriesReader()
  : Internal(new Internals)
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(1);
}

vtkAnimGCSeriesReader::~vtkAnimGCSeriesReader() = default;

void vtkAnimGCSeriesReader::AddFileName(const char* fileName)
{
  this->Internal->Files.emplace_back(fileName ? fileName : "");
  this->Internal->Window.clear();
  this->Modified();
}

void vtkAnimGCSeriesReader::RemoveAllFileNames()
{
  this->Internal->Files.clear();
  this->Internal->Window.clear();
  this->Modified();
}

void vtkAnimGCSeriesReader::AddTimeValue(double time)
{
  this->Internal->Times.push_back(time);
  this->Modified();
}

void vtkAnimGCSeriesReader::RemoveAllTimeValues()
{
  this->Internal->Times.clear();
  this->Modified();
}

void vtkAnimGCSeriesReader::SetThreads(int threads)
{
  threads = std::clamp(threads, 0, animgc::MaximumThreads);
  if (threads != this->Threads)
  {
    this->Threads = threads;
    this->Modified();
  }
}

vtkIdType vtkAnimGCSeriesReader::GetNumberOfFilesRead()
{
  return this->Internal->FilesRead;
}

int vtkAnimGCSeriesReader::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject");
  return 1;
}

int vtkAnimGCSeriesReader::RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  const Internals& in = *this->Internal;
  if (in.Files.empty())
  {
    vtkErrorMacro("No files to read.");
    return 0;
  }
  bool parallel = false;
  vtkNew<vtkXMLGenericDataObjectReader> probe;
  const int type = probe->ReadOutputType(in.Files.front().c_str(), parallel);
  if (type < 0)
  {
    vtkErrorMacro("'" << in.Files.front() << "' is not a VTK XML file this reader can read.");
    return 0;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = outInfo->Get(vtkDataObject::DATA_OBJECT());
  if (!output || output->GetDataObjectType() != type)
  {
    outInfo->Set(vtkDataObject::DATA_OBJECT(), vtkSmartPointer<vtkDataObject>::Take(vtkDataObjectTypes::NewDataObject(type)));
  }
  return 1;
}

int vtkAnimGCSeriesReader::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  const std::vector<double> steps = this->Internal->Steps();
  for (std::size_t k = 1; k < steps.size(); ++k)
  {
    if (!(steps[k] > steps[k - 1]))
    {
      vtkErrorMacro("The time values must increase: step " << k << " (t = " << steps[k] << ") follows t = " << steps[k - 1]);
      return 0;
    }
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (steps.empty())
  {
    return 1;
  }
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), steps.data(), static_cast<int>(steps.size()));
  const double range[2] = { steps.front(), steps.back() };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  return 1;
}

bool vtkAnimGCSeriesReader::ReadAhead(std::size_t first)
{
  Internals& in = *this->Internal;
  const unsigned threads = this->Threads > 0 ? static_cast<unsigned>(this->Threads)
                                             : std::max(1u, std::thread::hardware_concurrency());
  // A forward sweep frees what it has passed; the window holds two files per thread.
  in.Window.erase(in.Window.begin(), in.Window.lower_bound(first));
  std::vector<std::size_t> missing;
  for (std::size_t k = first; k < std::min(in.Files.size(), first + 2 * threads); ++k)
  {
    if (!in.Window.count(k))
    {
      missing.push_back(k);
    }
  }
  std::vector<vtkSmartPointer<vtkDataObject>> read(missing.size());
  std::vector<std::string> errors(missing.size());
  std::atomic<std::size_t> next{ 0 };
  const auto work = [&]()
  {
    for (std::size_t i = next++; i < missing.size(); i = next++)
    {
      vtkNew<vtkXMLGenericDataObjectReader> reader;
      vtkNew<ErrorKeeper> keeper;
      // Its executive's errors too: nothing goes to the output window from a thread.
      reader->AddObserver(vtkCommand::ErrorEvent, keeper);
      reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, keeper);
      reader->SetFileName(in.Files[missing[i]].c_str());
      reader->Update();
      vtkDataObject* output = reader->GetOutputDataObject(0);
      if (!keeper->Text.empty() || !output)
      {
        errors[i] = keeper->Text.empty() ? std::string("no data") : keeper->Text;
        continue;
      }
      read[i] = output;
      ++in.FilesRead;
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::min<std::size_t>(threads, missing.size()); ++t)
  {
    pool.emplace_back(work);
  }
  work();
  for (std::thread& t : pool)
  {
    t.join();
  }
  for (std::size_t i = 0; i < missing.size(); ++i)
  {
    if (read[i])
    {
      in.Window[missing[i]] = read[i];
    }
    else if (missing[i] == first)
    {
      vtkErrorMacro("Cannot read '" << in.Files[first] << "': " << errors[i]);
      return false;
    }
  }
  return true;
}

int vtkAnimGCSeriesReader::RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  Internals& in = *this->Internal;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = vtkDataObject::GetData(outInfo);
  const std::vector<double> steps = in.Steps();
  if (!output || steps.empty())
  {
    vtkErrorMacro("No files to read.");
    return 0;
  }
  const std::size_t step = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP())
    ? animgc::bridge::TimeIndex(steps, outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
    : 0;
  if (!in.Window.count(step) && !this->ReadAhead(step))
  {
    return 0;
  }
  vtkDataObject* data = in.Window[step];
  if (data->GetDataObjectType() != output->GetDataObjectType())
  {
    vtkErrorMacro("'" << in.Files[step] << "' holds a " << data->GetClassName() << ", the series' first file a "
                      << output->GetClassName() << ".");
    return 0;
  }
  output->ShallowCopy(data);
  output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), steps[step]);
  this->UpdateProgress(static_cast<double>(step + 1) / steps.size());
  return 1;
}

void vtkAnimGCSeriesReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Files: " << this->Internal->Files.size() << "\n"
     << indent << "Threads: " << this->Threads << "\n";
}
