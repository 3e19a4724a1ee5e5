// Internal: JSON <-> SPD record conversion shared by the reader, writer and checker.
// Every parse error throws SpdError(file, field, message).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "seal/scenarios/spd.hpp"

namespace seal::scenarios::detail {

using nlohmann::json;

// Parses a whole JSON file. SpdError(file, "", ...) when it is missing or not a regular file (a
// FIFO or device would block or never end); malformed JSON (syntax, a number out of double
// range such as 1e999) is SpdError(file, <JSON pointer of the value the parser stopped in>,
// "malformed JSON at line L, column C: <reason>").
json read_json_file(const std::filesystem::path& file);
// The same for JSON text read from `file` (named in the errors).
json parse_json_text(const std::string& text, const std::filesystem::path& file);
// Writes JSON atomically (temp + rename); throws SpdError on I/O failure.
void write_json_file(const std::filesystem::path& file, const json& j, int indent = -1);
void write_bytes_file(const std::filesystem::path& file, const void* data, std::size_t size);

double get_number(const json& j, const char* key, const std::filesystem::path& file,
                  const std::string& ctx);
std::string get_string(const json& j, const char* key, const std::filesystem::path& file,
                       const std::string& ctx);
// An optional string member: "" when absent.
std::string get_string_or(const json& j, const char* key, const std::filesystem::path& file,
                          const std::string& ctx);
std::int64_t parse_timestamp(const json& j, const char* key, const std::filesystem::path& file,
                             const std::string& ctx);

RigidTransform parse_transform(const json& j, const std::filesystem::path& file);
json transform_json(const RigidTransform& t);
CameraIntrinsic parse_intrinsic(const json& j, const std::filesystem::path& file);
json intrinsic_json(const CameraIntrinsic& k);
std::vector<SpdLabel> parse_labels(const json& j, const std::filesystem::path& file);
json labels_json(const std::vector<SpdLabel>& labels);

// data_info.json entry (paths and ids only).
SpdFrame parse_frame_info(const json& j, Side side, const std::filesystem::path& file,
                          std::size_t index);
json frame_info_json(const SpdFrame& f);
// Default relative paths for a frame id.
std::string calib_path(Side side, const char* kind, const std::string& frame_id);
std::string label_path(Side side, bool camera, const std::string& frame_id);

SpdCoopInfo parse_coop(const json& j, const std::filesystem::path& file, std::size_t index);
json coop_json(const SpdCoopInfo& c);

SidecarFrame parse_sidecar_frame(const json& j, const std::filesystem::path& file);
json sidecar_frame_json(const SidecarFrame& f);
// seal/infra_frames/<id>.json: {"description": "<text>"}, the text a string (may be empty).
std::string parse_infra_description(const json& j, const std::filesystem::path& file);
std::map<std::string, SidecarSequence> parse_sequences(const json& j,
                                                       const std::filesystem::path& file);
json sequences_json(const std::map<std::string, SidecarSequence>& seqs);

// Checks R orthonormal (|R R^T - I| < tol, det > 0); message on failure, "" when fine.
std::string rotation_problem(const RigidTransform& t);

}  // namespace seal::scenarios::detail
