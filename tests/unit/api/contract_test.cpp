// api/ against api/openapi.yaml and itself: the ErrorCode, JobState and BatchState
// enums list exactly the spec's enums, and the job and batch types of
// api/job_contract.h exactly the properties of their schemas; the worker protocol's bodies round-trip and
// Lease::fromJson refuses what the spec does not allow; the checkpoint codec; the
// stop rule shared by `photonfarm render` and the worker.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "api/checkpoint.h"
#include "api/error_code.h"
#include "api/job_contract.h"
#include "api/paths.h"
#include "api/states.h"
#include "api/stop_rule.h"
#include "api/worker_protocol.h"
#include "support/test_paths.h"

namespace pf::api {
namespace {

std::string spec() {
    std::ifstream in(test::sourceDir() / "api" / "openapi.yaml");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The names of the first flow-style `enum: [...]` after `anchor` in the spec.
std::set<std::string> specEnum(const std::string& anchor) {
    const std::string text = spec();
    const size_t at = text.find(anchor);
    EXPECT_NE(at, std::string::npos) << anchor;
    if (at == std::string::npos) return {};
    std::smatch m;
    const std::string rest = text.substr(at);
    EXPECT_TRUE(std::regex_search(rest, m, std::regex(R"(enum: \[([^\]]*)\])"))) << anchor;
    std::set<std::string> out;
    std::stringstream items(m[1].str());
    std::string item;
    while (std::getline(items, item, ',')) {
        item.erase(0, item.find_first_not_of(' '));
        item.erase(item.find_last_not_of(' ') + 1);
        out.insert(item);
    }
    return out;
}

// The property names of components/schemas/NAME: the keys under its shallowest
// `properties:` blocks (every alternative of a oneOf; nested objects are schemas of
// their own). The spec writes schemas in block style, four spaces in.
std::set<std::string> specProperties(const std::string& name) {
    std::stringstream text(spec());
    std::string line;
    bool inSchemas = false, inSchema = false;
    std::vector<std::string> block;
    while (std::getline(text, line)) {
        if (line == "  schemas:") inSchemas = true;
        else if (inSchemas && line == "    " + name + ":") inSchema = true;
        else if (inSchema && line.find_first_not_of(' ') <= 4) break;
        else if (inSchema) block.push_back(line);
    }
    EXPECT_TRUE(inSchema) << name << " is not in components/schemas";
    size_t shallowest = std::string::npos;
    for (const std::string& l : block)
        if (l.find_first_not_of(' ') < shallowest && l.substr(l.find_first_not_of(' ')) == "properties:")
            shallowest = l.find_first_not_of(' ');
    std::set<std::string> out;
    const std::regex key("^ {" + std::to_string(shallowest + 2) + "}([A-Za-z]+):");
    bool under = false;
    for (const std::string& l : block) {
        const size_t indent = l.find_first_not_of(' ');
        if (indent == shallowest) under = l.substr(indent) == "properties:";
        else if (indent < shallowest) under = false;
        std::smatch m;
        if (under && std::regex_search(l, m, key)) out.insert(m[1].str());
    }
    return out;
}

template <class T>
std::set<std::string> fieldsOf() {
    std::set<std::string> out;
    for (std::string_view f : T::kFields) EXPECT_TRUE(out.insert(std::string(f)).second) << f << " twice";
    return out;
}

TEST(Contract, JobAndBatchTypesHaveTheSpecsFields) {
    EXPECT_EQ(fieldsOf<JobCreate>(), specProperties("JobCreate"));
    EXPECT_EQ(fieldsOf<BatchCreate>(), specProperties("BatchCreate"));
    EXPECT_EQ(fieldsOf<FrameSpec>(), specProperties("FrameSpec"));
    EXPECT_EQ(fieldsOf<FrameSpec::Animation>(), specProperties("FrameAnimation"));
    EXPECT_EQ(fieldsOf<Job>(), specProperties("Job"));
    EXPECT_EQ(fieldsOf<JobLinks>(), specProperties("JobLinks"));
    EXPECT_EQ(fieldsOf<Batch>(), specProperties("Batch"));
    EXPECT_EQ(fieldsOf<BatchLinks>(), specProperties("BatchLinks"));
    EXPECT_EQ(fieldsOf<BatchResults>(), specProperties("BatchResults"));
    EXPECT_EQ(fieldsOf<BatchResultFrame>(), specProperties("BatchResultFrame"));
    // The reader itself: a schema's nested object is not its own property.
    EXPECT_EQ(specProperties("JobLinks").count("self"), 1u);
    EXPECT_EQ(specProperties("Job").count("self"), 0u);
    EXPECT_EQ(specProperties("InteractiveCamera"),
              (std::set<std::string>{"version", "cameraTransform", "yfov", "picks"}));
}

// The objects of web/contract.js, the browser client's one module of field names:
// schema → the wire names it maps its keys to (each key its own name).
std::map<std::string, std::set<std::string>> webNames() {
    std::ifstream in(test::sourceDir() / "web" / "contract.js");
    std::ostringstream text;
    text << in.rdbuf();
    const std::string js = text.str();
    std::map<std::string, std::set<std::string>> out;
    const std::regex object(R"(export const (\w+) = Object\.freeze\(\{([^}]*)\}\))"), entry(R"((\w+): '(\w+)')");
    for (auto o = std::sregex_iterator(js.begin(), js.end(), object); o != std::sregex_iterator(); ++o) {
        const std::string body = (*o)[2].str();
        std::set<std::string>& names = out[(*o)[1].str()];
        for (auto e = std::sregex_iterator(body.begin(), body.end(), entry); e != std::sregex_iterator(); ++e) {
            EXPECT_EQ((*e)[1].str(), (*e)[2].str()) << (*o)[1].str() << ": a key is its wire name";
            names.insert((*e)[2].str());
        }
    }
    return out;
}

TEST(Contract, WebNamesAreTheSpecsFields) {
    const auto names = webNames();
    EXPECT_EQ(names.size(), 3u) << "JobCreate, Job, JobLinks";
    for (const auto& [schema, fields] : names)
        EXPECT_EQ(fields, specProperties(schema)) << "web/contract.js: " << schema;
}

TEST(Contract, ErrorCodesAreTheSpecsEnum) {
    std::set<std::string> ours;
    for (ErrorCode c : kAllErrorCodes) {
        EXPECT_TRUE(ours.insert(std::string(toString(c))).second) << toString(c) << " twice";
        EXPECT_EQ(parseErrorCode(toString(c)), c);
    }
    EXPECT_EQ(ours, specEnum("code: {type: string, description: 'api/error_code.h'"));
    EXPECT_FALSE(parseErrorCode("stopping")) << "one name for shutting down: shutting_down";
}

TEST(Contract, JobAndBatchStatesAreTheSpecsEnums) {
    std::set<std::string> jobs, batches;
    for (JobState s : kAllJobStates) {
        jobs.insert(std::string(toString(s)));
        EXPECT_EQ(parseJobState(toString(s)), s);
    }
    for (BatchState s : kAllBatchStates) {
        batches.insert(std::string(toString(s)));
        EXPECT_EQ(parseBatchState(toString(s)), s);
    }
    EXPECT_EQ(jobs, specEnum("    JobState:"));
    EXPECT_EQ(batches, specEnum("    BatchState:"));
    EXPECT_FALSE(parseJobState("partial"));
    EXPECT_TRUE(isFinished(JobState::kCancelled));
    EXPECT_FALSE(isFinished(JobState::kRunning));
}

TEST(Contract, EveryClientPathIsInTheSpec) {
    const std::string text = spec();
    for (const std::string& path :
         {paths::kScenes, paths::kJobs, paths::kBatches, paths::kWorkers, paths::kLeases, paths::scene("{id}"),
          paths::sceneFile("{id}"), paths::job("{id}"), paths::jobResultExr("{id}"), paths::batch("{id}"),
          paths::workerEnable("{id}"), paths::lease("{id}", "heartbeat"), paths::lease("{id}", "preview"),
          paths::lease("{id}", "tiles"), paths::lease("{id}", "checkpoint"), paths::lease("{id}", "result"),
          paths::lease("{id}", "fail"), paths::events(paths::job("{id}")), paths::events(paths::batch("{id}"))})
        EXPECT_NE(text.find("\n  " + path + ":"), std::string::npos) << path;
}

Lease sampleLease() {
    Lease l;
    l.id = "lease_0123456789abcdef01234567";
    l.expiresAt = 1'700'000'030'000;
    l.ttlSeconds = 30;
    l.job = {"job_0123456789abcdef", {{"width", 64}, {"passes", 4}}, 4};
    l.scene = {std::string(64, 'a'), "glb", paths::sceneFile(std::string(64, 'a'))};
    return l;
}

TEST(Contract, LeaseRoundTripsAndIsStrict) {
    Lease l = sampleLease();
    Lease back = Lease::fromJson(l.toJson());
    EXPECT_EQ(back.toJson(), l.toJson());
    EXPECT_FALSE(back.checkpoint);
    EXPECT_TRUE(l.toJson()["checkpoint"].is_null()) << "the spec's Lease has checkpoint: null when there is none";

    l.checkpoint = Lease::Checkpoint{paths::lease(l.id, "checkpoint"), 3};
    back = Lease::fromJson(l.toJson());
    ASSERT_TRUE(back.checkpoint);
    EXPECT_EQ(back.checkpoint->passes, 3);

    // No silent defaults: every field the worker needs must be there, typed.
    for (const char* key : {"id", "ttlSeconds", "job", "scene", "checkpoint", "expiresAt"}) {
        nlohmann::json j = l.toJson();
        j.erase(key);
        EXPECT_THROW(Lease::fromJson(j), WireError) << key;
    }
    nlohmann::json j = l.toJson();
    j["ttlSeconds"] = "30";
    EXPECT_THROW(Lease::fromJson(j), WireError);
    j = l.toJson();
    j["job"].erase("settings");
    EXPECT_THROW(Lease::fromJson(j), WireError);
    j = l.toJson();
    j["ttlSeconds"] = 0;
    EXPECT_THROW(Lease::fromJson(j), WireError);
    EXPECT_THROW(Lease::fromJson(nullptr), WireError);
}

TEST(Contract, HeartbeatBodies) {
    const nlohmann::json first = Heartbeat{3, 0.25, 1.5, 1e6}.toJson();
    EXPECT_EQ(first, nlohmann::json(
                         {{"passes", 3}, {"errorEstimate", 0.25}, {"passSeconds", 1.5}, {"photonsPerSecond", 1e6}}));
    const nlohmann::json bare = Heartbeat{1, std::nullopt, std::nullopt, std::nullopt}.toJson();
    EXPECT_EQ(bare, nlohmann::json({{"passes", 1}, {"errorEstimate", nullptr}}));
    EXPECT_EQ((HeartbeatReply{true, std::nullopt}.toJson()), nlohmann::json({{"cancel", true}}));
    const HeartbeatReply r = HeartbeatReply::fromJson({{"cancel", false}, {"expiresAt", 5}});
    EXPECT_FALSE(r.cancel);
    EXPECT_EQ(r.expiresAt, 5);
    EXPECT_THROW(HeartbeatReply::fromJson(nlohmann::json::object()), WireError);
}

TEST(Contract, CheckpointRoundTrips) {
    const std::vector<float> even = {1, 2, 3, 4, 5, 6}, odd = {6, 5, 4, 3, 2, 1};
    const std::string bytes = encodeCheckpoint(2, 1, 3, 0.5f, even, odd);
    EXPECT_EQ(bytes.size(), checkpointBytes(2, 1));
    CheckpointHeader h;
    EXPECT_EQ(checkCheckpoint(bytes, 2, 1, 10, &h), "");
    EXPECT_EQ(h.passes, 3u);
    const CheckpointData d = decodeCheckpoint(bytes);
    EXPECT_EQ(d.evenSum, even);
    EXPECT_EQ(d.oddSum, odd);
    EXPECT_EQ(d.photonRadius, 0.5f);
    EXPECT_NE(checkCheckpoint(bytes, 2, 2, 10, nullptr), "") << "another image size";
    EXPECT_NE(checkCheckpoint(bytes, 2, 1, 2, nullptr), "") << "more passes than the job has";
    EXPECT_NE(checkCheckpoint(bytes.substr(0, bytes.size() - 1), 2, 1, 10, nullptr), "") << "cut short";
}

// Version 3 carries SPPM's per-pixel statistics: whole slot layers of 2 maps x pixels x
// 8 floats. The server's checks follow the header's layer count.
TEST(Contract, CheckpointCarriesSppmStatistics) {
    const std::vector<float> even(6, 1.0f), odd(6, 2.0f);
    std::vector<float> sppm(sppmFloats(2, 1, 2));  // two slot layers
    for (size_t i = 0; i < sppm.size(); ++i) sppm[i] = float(i) * 0.25f;
    const std::string bytes = encodeCheckpoint(2, 1, 3, 0.5f, even, odd, sppm);
    EXPECT_EQ(bytes.size(), checkpointBytes(2, 1, 2));
    CheckpointHeader h;
    ASSERT_EQ(checkCheckpoint(bytes, 2, 1, 10, &h), "");
    EXPECT_EQ(h.version, kCheckpointVersion);
    EXPECT_EQ(h.sppmLayers, 2u);
    const CheckpointData d = decodeCheckpoint(bytes);
    EXPECT_EQ(d.sppm, sppm);
    EXPECT_EQ(d.evenSum, even);
    EXPECT_EQ(d.oddSum, odd);
    EXPECT_NE(checkCheckpoint(bytes.substr(0, bytes.size() - 4), 2, 1, 10, nullptr), "") << "a float short";
    std::string tooMany = bytes;
    const uint32_t layers = kMaxSppmLayers + 1;
    std::memcpy(tooMany.data() + 24, &layers, 4);
    EXPECT_NE(checkCheckpoint(tooMany, 2, 1, 10, nullptr).find("SPPM slot layers"), std::string::npos);

    // Statistics that are not whole layers are left out, not sent cut.
    sppm.pop_back();
    const std::string partial = encodeCheckpoint(2, 1, 3, 0.5f, even, odd, sppm);
    ASSERT_EQ(checkCheckpoint(partial, 2, 1, 10, &h), "");
    EXPECT_EQ(h.sppmLayers, 0u);
    EXPECT_TRUE(decodeCheckpoint(partial).sppm.empty());
}

// A checkpoint that would pass kCheckpointSppmMaxBytes with the statistics goes
// without them (its resume reseeds the radii) rather than being refused as too large.
TEST(Contract, LargeCheckpointLeavesSppmOut) {
    const uint32_t w = 1200, hgt = 1000;
    const std::vector<float> even(size_t(w) * hgt * 3), odd(size_t(w) * hgt * 3);
    const std::vector<float> sppm(sppmFloats(w, hgt, 1));
    ASSERT_GT(checkpointBytes(w, hgt, 1), kCheckpointSppmMaxBytes);
    const std::string bytes = encodeCheckpoint(int(w), int(hgt), 1, 0.1f, even, odd, sppm);
    CheckpointHeader h;
    ASSERT_EQ(checkCheckpoint(bytes, int(w), int(hgt), 4, &h), "");
    EXPECT_EQ(h.sppmLayers, 0u);
    EXPECT_EQ(bytes.size(), checkpointBytes(w, hgt, 0));
}

// Checkpoints stored before version 3 (24-byte header, no statistics) still resume.
TEST(Contract, VersionTwoCheckpointsStillDecode) {
    const std::vector<float> even = {1, 2, 3}, odd = {4, 5, 6};
    std::string v2 = "PFCK";
    const uint32_t fields[4] = {2, 1, 1, 5};
    const float radius = 0.25f;
    v2.append(reinterpret_cast<const char*>(fields), sizeof fields);
    v2.append(reinterpret_cast<const char*>(&radius), 4);
    v2.append(reinterpret_cast<const char*>(even.data()), 12);
    v2.append(reinterpret_cast<const char*>(odd.data()), 12);
    EXPECT_EQ(v2.size(), checkpointBytes(1, 1, 0, 2));
    CheckpointHeader h;
    ASSERT_EQ(checkCheckpoint(v2, 1, 1, 8, &h), "");
    EXPECT_EQ(h.version, 2u);
    const CheckpointData d = decodeCheckpoint(v2);
    EXPECT_EQ(d.passes, 5);
    EXPECT_EQ(d.photonRadius, 0.25f);
    EXPECT_EQ(d.evenSum, even);
    EXPECT_EQ(d.oddSum, odd);
    EXPECT_TRUE(d.sppm.empty());
    std::string v5 = v2;
    v5[4] = 5;
    EXPECT_NE(checkCheckpoint(v5, 1, 1, 8, nullptr).find("not supported"), std::string::npos);
}

// Version 4 carries the eye-sample schedule's measure; version 3 (28-byte header)
// still resumes, without it (every later photon map then serves one eye sample).
TEST(Contract, CheckpointsCarryThePhotonWorkAndVersionThreeStillDecodes) {
    const std::vector<float> even = {1, 2, 3}, odd = {4, 5, 6};
    const std::string v4 = encodeCheckpoint(1, 1, 3, 0.5f, even, odd, {}, 2.5e-5f);
    CheckpointHeader h;
    ASSERT_EQ(checkCheckpoint(v4, 1, 1, 8, &h), "");
    EXPECT_EQ(h.version, 4u);
    EXPECT_EQ(decodeCheckpoint(v4).photonWorkPerPhoton, 2.5e-5f);
    EXPECT_EQ(decodeCheckpoint(v4).oddSum, odd);

    std::string v3 = v4.substr(0, kCheckpointHeaderBytesV3) + v4.substr(kCheckpointHeaderBytes);
    v3[4] = 3;
    ASSERT_EQ(checkCheckpoint(v3, 1, 1, 8, &h), "");
    const CheckpointData d = decodeCheckpoint(v3);
    EXPECT_EQ(d.photonWorkPerPhoton, 0.0f);
    EXPECT_EQ(d.evenSum, even);
    EXPECT_EQ(d.oddSum, odd);

    for (float bad : {-1.0f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()}) {
        const std::string b = encodeCheckpoint(1, 1, 3, 0.5f, even, odd, {}, bad);
        EXPECT_NE(checkCheckpoint(b, 1, 1, 8, nullptr).find("photon work"), std::string::npos) << bad;
    }
}

TEST(StopRule, PassesTargetErrorAndTimeLimit) {
    RenderSettings s;
    s.passes = 8;
    EXPECT_EQ(stopAfterPass(s, 7, 0.0, 1e9), StopReason::kNone) << "no target error, no time limit";
    EXPECT_EQ(stopAfterPass(s, 8, std::nullopt, 0), StopReason::kPasses);
    s.targetError = 0.01;
    EXPECT_EQ(stopAfterPass(s, 2, 0.001, 0), StopReason::kNone) << "too early to judge";
    EXPECT_EQ(stopAfterPass(s, 5, 0.001, 0), StopReason::kNone) << "only after even passes";
    EXPECT_EQ(stopAfterPass(s, 4, 0.001, 0), StopReason::kTargetError);
    EXPECT_EQ(stopAfterPass(s, 4, 0.02, 0), StopReason::kNone);
    EXPECT_EQ(stopAfterPass(s, 4, std::nullopt, 0), StopReason::kNone) << "no finite estimate";
    EXPECT_EQ(stopAfterPass(s, 8, 0.001, 0), StopReason::kTargetError) << "the reason even on the last pass";
    EXPECT_TRUE(estimateDecides(s, 6));
    EXPECT_FALSE(estimateDecides(s, 3));
    s.timeLimit = 2;
    EXPECT_EQ(stopAfterPass(s, 3, std::nullopt, 1.9), StopReason::kNone);
    EXPECT_EQ(stopAfterPass(s, 3, std::nullopt, 2.0), StopReason::kTimeLimit);
    EXPECT_EQ(stopAfterPass(s, 8, std::nullopt, 2.0), StopReason::kTimeLimit);
    EXPECT_EQ(toString(StopReason::kTargetError), "targetError");
}

}  // namespace
}  // namespace pf::api
