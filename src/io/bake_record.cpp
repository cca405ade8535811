// SPDX-License-Identifier: MIT
#include "io/bake_record.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.h"
#include "io/json_input.h"
#include "io/json_text.h"
#include "io/records.h"

namespace shbake::io {

std::vector<RepresentationCandidateRecord> cheaper_rejected(const RepresentationChoiceRecord& choice) {
  std::vector<RepresentationCandidateRecord> out;
  for (const RepresentationCandidateRecord& c : choice.candidates) {
    if (c.name != choice.chosen && c.floats <= choice.floats) out.push_back(c);
  }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.floats < b.floats; });
  return out;
}

std::string explain_choice(const RepresentationChoiceRecord& choice) {
  const auto num = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return std::string(buf);
  };
  std::string s = choice.chosen + ", " + std::to_string(choice.floats) + " floats, " + choice.metric + " error " +
                  num(choice.error) + " <= " + num(choice.budget);
  const std::vector<RepresentationCandidateRecord> rejected = cheaper_rejected(choice);
  if (rejected.empty()) return s + "; no candidate has fewer floats";
  s += "; rejected with no more floats:";
  for (std::size_t k = 0; k < rejected.size(); ++k) {
    const RepresentationCandidateRecord& c = rejected[k];
    s += std::string(k == 0 ? " " : ", ") + c.name + " (" + std::to_string(c.floats) + " floats) " + num(c.error) +
         (c.error > choice.budget ? " > " + num(choice.budget) : ", same floats, larger error");
  }
  return s;
}

std::string format_bake_record(const BakeRecord& r) {
  Json j;
  j["format"] = kBakeRecordFormat;
  j["schema_version"] = kBakeRecordSchemaVersion;
  j["tool"] = tool_json();
  j["tool"]["version"] = r.tool_version;
  j["output"] = r.output;
  j["output_sha256"] = r.output_sha256;
  j["inputs"] = Json::array();
  for (const RecordInput& in : r.inputs) {
    Json e;
    e["path"] = in.path;
    e["sha256"] = in.sha256;
    j["inputs"].push_back(e);
  }
  j["options_sha256"] = r.options_sha256;
  j["options"] = r.options;
  if (r.degree_choice) {
    const DegreeChoiceRecord& d = *r.degree_choice;
    Json c;
    c["lmax"] = d.lmax;
    c["out_of_band"] = finite_number(d.out_of_band, "out_of_band");
    c["worst_wo"] = Json::array();
    for (const double v : d.worst_wo) c["worst_wo"].push_back(finite_number(v, "worst_wo"));
    c["worst_by_lmax"] = Json::array();
    for (const double v : d.worst_by_lmax) c["worst_by_lmax"].push_back(finite_number(v, "worst_by_lmax"));
    j["degree_choice"] = c;
  }
  if (r.representation_choice) {
    const RepresentationChoiceRecord& rc = *r.representation_choice;
    Json c;
    c["budget"] = finite_number(rc.budget, "budget");
    c["metric"] = rc.metric;
    c["representation"] = rc.chosen;
    c["floats"] = rc.floats;
    c["error"] = finite_number(rc.error, "error");
    c["candidates"] = Json::array();
    for (const RepresentationCandidateRecord& k : rc.candidates) {
      Json e;
      e["representation"] = k.name;
      e["floats"] = k.floats;
      e["error"] = finite_number(k.error, "error");
      c["candidates"].push_back(e);
    }
    j["representation_choice"] = c;
  }
  return to_json_text(j);
}

std::optional<BakeRecord> parse_bake_record(std::string_view text) {
  try {
    const InputJson j = parse_json_input(text, {"bake record", "reading"});
    if (j.at("format") != kBakeRecordFormat || j.at("schema_version") != kBakeRecordSchemaVersion) {
      return std::nullopt;
    }
    BakeRecord r;
    r.tool_version = j.at("tool").at("version").get<std::string>();
    r.output = j.at("output").get<std::string>();
    r.output_sha256 = j.at("output_sha256").get<std::string>();
    for (const InputJson& e : j.at("inputs")) {
      r.inputs.push_back({e.at("path").get<std::string>(), e.at("sha256").get<std::string>()});
    }
    r.options_sha256 = j.at("options_sha256").get<std::string>();
    r.options = j.at("options").get<std::string>();
    if (const auto c = j.find("degree_choice"); c != j.end()) {
      DegreeChoiceRecord d;
      d.lmax = c->at("lmax").get<int>();
      d.out_of_band = c->at("out_of_band").get<double>();
      const InputJson& w = c->at("worst_wo");
      if (w.size() != 3) return std::nullopt;
      for (std::size_t k = 0; k < 3; ++k) d.worst_wo[k] = w[k].get<double>();
      d.worst_by_lmax = c->at("worst_by_lmax").get<std::vector<double>>();
      r.degree_choice = d;
    }
    if (const auto c = j.find("representation_choice"); c != j.end()) {
      RepresentationChoiceRecord rc;
      rc.budget = c->at("budget").get<double>();
      rc.metric = c->at("metric").get<std::string>();
      rc.chosen = c->at("representation").get<std::string>();
      rc.floats = c->at("floats").get<int>();
      rc.error = c->at("error").get<double>();
      for (const InputJson& e : c->at("candidates")) {
        rc.candidates.push_back(
            {e.at("representation").get<std::string>(), e.at("floats").get<int>(), e.at("error").get<double>()});
      }
      r.representation_choice = rc;
    }
    return r;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  } catch (const Error&) {  // not JSON, or beyond the bounds of json_input.h
    return std::nullopt;
  }
}

std::string record_path(const std::string& output_path) {
  const std::filesystem::path p(output_path);
  return (p.parent_path() / kRecordFolder / (p.filename().string() + ".record.json")).string();
}

}  // namespace shbake::io
