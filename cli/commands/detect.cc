// forager detect IMAGE: runs the controller's vision stage (forager/vision.h) on one image file
// and prints what it saw as JSON: blobs per colour (centre, area, bearing, distance, tag id),
// AprilTags, the obstacle flags and the gripper flag. For tuning colour ranges and regions on
// rendered or camera images.
//
//   forager detect out/view.png
//   forager detect photo.jpg --profile bupimo --params models/params/bupimo.json
//
// --params takes a controller parameter file (its "profile" and "vision" keys are used) or a
// bare "vision" section. --profile overrides the file's profile.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "command.h"
#include "forager/image_header.h"
#include "forager/json_reader.h"
#include "forager/text_file.h"
#include "forager/vision.h"

namespace forager::cli {
namespace {

struct DetectArgs {
  std::string image;
  std::string profile;
  std::string params;
  std::string method;
  bool tags = false;
  bool print_params = false;
  int bench = 0;
};

// The vision section to apply, with its "profile", from --params and --profile.
nlohmann::json VisionSection(const DetectArgs& a) {
  nlohmann::json section = nlohmann::json::object();
  std::string file_profile;
  if (!a.params.empty()) {
    std::string text, error;
    nlohmann::json j;
    if (!ReadTextFile(a.params, &text, &error, "params file") ||
        !ParseJsonText(text, a.params, &j, &error)) {
      throw BadInput(error);
    }
    if (!j.is_object()) throw BadInput(a.params + ": expected a JSON object");
    if (j.contains("vision") || j.contains("behaviour")) {
      // A controller parameter file: {"profile", "vision", "behaviour"}.
      if (j.contains("profile") && j["profile"].is_string()) {
        file_profile = j["profile"].get<std::string>();
      }
      section = j.value("vision", nlohmann::json::object());
    } else {
      section = j;  // a bare vision section
    }
    if (!section.is_object()) throw BadInput(a.params + ": vision: expected an object");
  }
  if (!a.profile.empty()) {
    section["profile"] = a.profile;
  } else if (!section.contains("profile") && !file_profile.empty()) {
    section["profile"] = file_profile;
  }
  if (!a.method.empty()) section["method"] = a.method;
  if (a.tags) section["tags"]["enabled"] = true;
  return section;
}

int Detect(const DetectArgs& a) {
  VisionParams params;
  std::string error;
  if (!ParseVisionParams(VisionSection(a), &params, &error)) {
    throw BadInput((a.params.empty() ? std::string() : a.params + ": ") + error);
  }
  if (!std::filesystem::is_regular_file(a.image)) throw BadInput("no image file " + a.image);
  // Bounded before decoding: the header's size, not the file's, decides the memory.
  if (!CheckImageBeforeDecoding(a.image, &error)) throw BadInput(error);
  const cv::Mat image = cv::imread(a.image, cv::IMREAD_COLOR);  // BGR
  if (image.empty()) throw BadInput("cannot decode image " + a.image);

  Vision vision(params);
  Percept percept;
  if (!vision.Perceive(image, PixelOrder::kBgr, &percept, &error)) {
    throw BadInput(a.image + ": " + error);
  }
  nlohmann::ordered_json out;
  out["image"] = a.image;
  out["width"] = image.cols;
  out["height"] = image.rows;
  out["profile"] = ProfileName(params.profile());
  out["percept"] = PerceptToJson(percept);
  if (a.bench > 0) {
    cv::Mat rgb;
    cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
    out["perceive_ms"] = BenchmarkVisionMs(params, a.bench, rgb);
  }
  if (a.print_params) out["params"] = VisionParamsToJson(params);
  std::cout << out.dump(2) << "\n";
  return kExitOk;
}

Registrar reg("detect", "Run the vision stage on one image and print its detections as JSON",
              [](CLI::App& sub) {
                auto a = std::make_shared<DetectArgs>();
                sub.add_option("IMAGE", a->image, "image file (PNG, JPEG, ...)")->required();
                sub.add_option("--profile", a->profile, "image profile")
                    ->check(CLI::IsMember({"simbot", "bupimo"}));
                sub.add_option("--params", a->params,
                               "controller parameter file, or a bare \"vision\" section (JSON)");
                sub.add_option("--method", a->method, "colour classifier")
                    ->check(CLI::IsMember({"single_pass", "per_colour"}));
                sub.add_flag("--tags", a->tags, "decode AprilTag 16h5 tags (on for bupimo)");
                sub.add_flag("--print-params", a->print_params,
                             "also print the effective vision parameters");
                sub.add_option("--bench", a->bench, "also time Perceive over N calls (ms)")
                    ->check(CLI::NonNegativeNumber);
                return [a]() { return Detect(*a); };
              });

}  // namespace
}  // namespace forager::cli
