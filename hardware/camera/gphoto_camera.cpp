#include "hardware/camera/gphoto_camera.h"

#include <gphoto2/gphoto2.h>

#include <cstdlib>
#include <thread>

#include "cell/error.h"

namespace cb::hardware::camera {
namespace {

constexpr const char* kDirectoryModel = "Directory Browse";
// Sub-folders deeper than this are not searched for new files (a DSLR's DCIM/100NIKON is 2).
constexpr int kMaxFolderDepth = 4;

bool IsDiskPort(const std::string& port) { return port.rfind("disk:", 0) == 0; }

// RAII for the libgphoto2 objects this file creates.
struct ListDeleter {
  void operator()(CameraList* l) const { gp_list_free(l); }
};
using ListPtr = std::unique_ptr<CameraList, ListDeleter>;
ListPtr NewList() {
  CameraList* l = nullptr;
  if (gp_list_new(&l) < GP_OK) throw Error("libgphoto2: cannot allocate a list");
  return ListPtr(l);
}
struct FileDeleter {
  void operator()(::CameraFile* f) const { gp_file_unref(f); }
};

}  // namespace

bool CameraSelector::IsValid(std::string* why) const {
  if (port.empty() == serial.empty()) {
    if (why) *why = "a camera needs exactly one of `port` and `serial`";
    return false;
  }
  return true;
}

std::string CameraSelector::Describe() const {
  return port.empty() ? "serial " + serial : "port " + port;
}

std::string CameraFile::Path() const {
  std::string path = folder;
  if (path.empty() || path.back() != '/') path += '/';
  return path + name;
}

struct GphotoCamera::Impl {
  std::string name;
  GPContext* context = nullptr;
  Camera* camera = nullptr;
  bool can_trigger = false;
  std::set<std::string> known;  // files present at the last Trigger()

  ~Impl() {
    if (camera) {
      gp_camera_exit(camera, context);
      gp_camera_unref(camera);
    }
    if (context) gp_context_unref(context);
  }

  void Check(int result, const std::string& what) const {
    if (result < GP_OK)
      throw Error(name + ": " + what + " failed: " + gp_result_as_string(result));
  }

  // Opens `model` on `port` into `camera` (which must be new).
  void Open(const std::string& model, const std::string& port) {
    CameraAbilitiesList* abilities = nullptr;
    Check(gp_abilities_list_new(&abilities), "loading camera drivers");
    std::unique_ptr<CameraAbilitiesList, int (*)(CameraAbilitiesList*)> abilities_guard(
        abilities, gp_abilities_list_free);
    Check(gp_abilities_list_load(abilities, context), "loading camera drivers");
    if (!model.empty()) {
      const int m = gp_abilities_list_lookup_model(abilities, model.c_str());
      if (m < GP_OK) throw Error(name + ": no libgphoto2 driver for the model '" + model + "'");
      CameraAbilities a;
      Check(gp_abilities_list_get_abilities(abilities, m, &a), "reading the driver");
      Check(gp_camera_set_abilities(camera, a), "choosing the driver");
      can_trigger = (a.operations & GP_OPERATION_TRIGGER_CAPTURE) != 0;
    }
    GPPortInfoList* ports = nullptr;
    Check(gp_port_info_list_new(&ports), "listing ports");
    std::unique_ptr<GPPortInfoList, int (*)(GPPortInfoList*)> ports_guard(ports,
                                                                         gp_port_info_list_free);
    Check(gp_port_info_list_load(ports), "listing ports");
    const int p = gp_port_info_list_lookup_path(ports, port.c_str());
    if (p < GP_OK) throw Error(name + ": no such port '" + port + "'");
    GPPortInfo info;
    Check(gp_port_info_list_get_info(ports, p, &info), "reading the port");
    Check(gp_camera_set_port_info(camera, info), "choosing the port");
    Check(gp_camera_init(camera, context), "opening the camera");
    if (model.empty()) {
      CameraAbilities a;
      Check(gp_camera_get_abilities(camera, &a), "reading the driver");
      can_trigger = (a.operations & GP_OPERATION_TRIGGER_CAPTURE) != 0;
    }
  }

  void ListInto(const std::string& folder, int depth, std::vector<CameraFile>* out) {
    ListPtr files = NewList();
    Check(gp_camera_folder_list_files(camera, folder.c_str(), files.get(), context),
          "listing " + folder);
    for (int i = 0; i < gp_list_count(files.get()); ++i) {
      const char* n = nullptr;
      gp_list_get_name(files.get(), i, &n);
      out->push_back({folder, n});
    }
    if (depth >= kMaxFolderDepth) return;
    ListPtr folders = NewList();
    Check(gp_camera_folder_list_folders(camera, folder.c_str(), folders.get(), context),
          "listing " + folder);
    for (int i = 0; i < gp_list_count(folders.get()); ++i) {
      const char* n = nullptr;
      gp_list_get_name(folders.get(), i, &n);
      std::string sub = folder;
      if (sub.back() != '/') sub += '/';
      ListInto(sub + n, depth + 1, out);
    }
  }
};

GphotoCamera::GphotoCamera(const CameraSelector& selector, std::string label)
    : impl_(std::make_unique<Impl>()) {
  impl_->name = label + " camera (" + selector.Describe() + ")";
  std::string why;
  if (!selector.IsValid(&why)) throw Error(impl_->name + ": " + why);
  impl_->context = gp_context_new();
  if (!impl_->context) throw Error(impl_->name + ": libgphoto2 cannot make a context");
  impl_->Check(gp_camera_new(&impl_->camera), "allocating");

  std::string port = selector.port;
  std::string model = selector.model;
  if (!selector.serial.empty()) {
    // The serial number is a camera setting: open each detected camera and ask it.
    std::string seen;
    for (const DetectedCamera& d : DetectCameras()) {
      std::string serial;
      try {
        GphotoCamera probe(CameraSelector{d.port, "", d.model}, label);
        CameraWidget* widget = nullptr;
        if (gp_camera_get_single_config(probe.impl_->camera, "serialnumber", &widget,
                                        probe.impl_->context) >= GP_OK) {
          const char* text = nullptr;
          if (gp_widget_get_value(widget, &text) >= GP_OK && text) serial = text;
          gp_widget_free(widget);
        }
      } catch (const Error&) {
        // A camera that cannot be opened is not the one asked for; it is named below.
      }
      seen += (seen.empty() ? "" : ", ") + d.model + " on " + d.port +
              (serial.empty() ? " (no serial number)" : " (serial " + serial + ")");
      if (serial == selector.serial) {
        port = d.port;
        if (model.empty()) model = d.model;
        break;
      }
    }
    if (port.empty())
      throw Error(impl_->name + ": no detected camera has this serial number; detected: " +
                  (seen.empty() ? "none" : seen));
  }
  if (model.empty() && IsDiskPort(port)) model = kDirectoryModel;
  impl_->name = label + " camera (port " + port + (model.empty() ? "" : ", " + model) + ")";
  impl_->Open(model, port);
  for (const CameraFile& f : ListFiles()) impl_->known.insert(f.Path());
}

GphotoCamera::~GphotoCamera() = default;

bool GphotoCamera::CanTrigger() const { return impl_->can_trigger; }

const std::string& GphotoCamera::name() const { return impl_->name; }

std::vector<CameraFile> GphotoCamera::ListFiles(const std::string& folder) {
  // The driver caches listings; a new file appears only after the cache is dropped.
  impl_->Check(gp_filesystem_reset(impl_->camera->fs), "refreshing the file list");
  std::vector<CameraFile> out;
  impl_->ListInto(folder, 0, &out);
  return out;
}

void GphotoCamera::Trigger() {
  if (!impl_->can_trigger) return;  // the next file not seen before is this capture's
  impl_->known.clear();
  for (const CameraFile& f : ListFiles()) impl_->known.insert(f.Path());
  impl_->Check(gp_camera_trigger_capture(impl_->camera, impl_->context), "trigger");
}

std::optional<CameraFile> GphotoCamera::WaitForNewFile(std::chrono::milliseconds timeout,
                                                       std::chrono::milliseconds poll) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline = Clock::now() + timeout;
  while (true) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (impl_->can_trigger) {
      CameraEventType type = GP_EVENT_UNKNOWN;
      void* data = nullptr;
      const int wait_ms = static_cast<int>(std::max<int64_t>(1, std::min(left, poll).count()));
      impl_->Check(gp_camera_wait_for_event(impl_->camera, wait_ms, &type, &data, impl_->context),
                   "waiting for the capture");
      std::optional<CameraFile> added;
      if (type == GP_EVENT_FILE_ADDED && data) {
        const auto* path = static_cast<const CameraFilePath*>(data);
        added = CameraFile{path->folder, path->name};
      }
      std::free(data);  // libgphoto2 hands over ownership of every event's data
      if (added && !impl_->known.count(added->Path())) {
        impl_->known.insert(added->Path());
        return added;
      }
    } else {
      for (const CameraFile& f : ListFiles()) {
        if (impl_->known.insert(f.Path()).second) return f;
      }
      std::this_thread::sleep_for(std::min(poll, std::max(left, std::chrono::milliseconds(0))));
    }
    if (Clock::now() >= deadline) return std::nullopt;
  }
}

std::vector<uint8_t> GphotoCamera::Download(const CameraFile& file) {
  ::CameraFile* raw = nullptr;
  impl_->Check(gp_file_new(&raw), "allocating a file");
  std::unique_ptr<::CameraFile, FileDeleter> guard(raw);
  impl_->Check(gp_camera_file_get(impl_->camera, file.folder.c_str(), file.name.c_str(),
                                  GP_FILE_TYPE_NORMAL, raw, impl_->context),
               "downloading " + file.Path());
  const char* data = nullptr;
  unsigned long size = 0;
  impl_->Check(gp_file_get_data_and_size(raw, &data, &size), "reading " + file.Path());
  return std::vector<uint8_t>(data, data + size);
}

void GphotoCamera::Delete(const CameraFile& file) {
  impl_->Check(gp_camera_file_delete(impl_->camera, file.folder.c_str(), file.name.c_str(),
                                     impl_->context),
               "deleting " + file.Path());
  impl_->known.erase(file.Path());
}

std::vector<DetectedCamera> DetectCameras() {
  GPContext* context = gp_context_new();
  if (!context) throw Error("libgphoto2: cannot make a context");
  std::unique_ptr<GPContext, void (*)(GPContext*)> guard(context, gp_context_unref);
  ListPtr list = NewList();
  const int n = gp_camera_autodetect(list.get(), context);
  if (n < GP_OK) throw Error(std::string("libgphoto2: detecting cameras failed: ") +
                             gp_result_as_string(n));
  std::vector<DetectedCamera> out;
  for (int i = 0; i < gp_list_count(list.get()); ++i) {
    const char* model = nullptr;
    const char* port = nullptr;
    gp_list_get_name(list.get(), i, &model);
    gp_list_get_value(list.get(), i, &port);
    out.push_back({model ? model : "", port ? port : ""});
  }
  return out;
}

}  // namespace cb::hardware::camera
