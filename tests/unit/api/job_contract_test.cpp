// api/job_contract.h: the job and batch bodies round-trip, write exactly their fields,
// and refuse what the spec does not allow with the field's JSON pointer and the error
// code the server answers with. (That the fields are the spec's is contract_test.cpp.)
#include <gtest/gtest.h>

#include <set>

#include "api/job_contract.h"

namespace pf::api {
namespace {

template <class T>
std::set<std::string> fieldsOf() {
    std::set<std::string> out;
    for (std::string_view f : T::kFields) out.insert(std::string(f));
    return out;
}

std::set<std::string> keysOf(const nlohmann::json& j) {
    std::set<std::string> out;
    for (const auto& [key, value] : j.items()) out.insert(key);
    return out;
}

// The code and pointer of what fromJson refuses; "" when it accepts.
template <class F>
std::string refusal(F&& read) {
    try {
        read();
    } catch (const ContractError& e) {
        return std::string(toString(e.code())) + " " + e.pointer();
    }
    return "";
}

Job fullJob() {
    Job j;
    j.id = "job_0123456789abcdef";
    j.name = "shot";
    j.scene = std::string(64, 'a');
    j.owner = "default";
    j.state = JobState::kDone;
    j.priority = 3;
    j.settings = {{"width", 32}, {"passes", 2}};
    j.passes = j.passesTotal = j.samplesPerPixel = 2;
    j.photonsPerPass = 2000;
    j.checkpointPasses = 1;
    j.elapsedSeconds = 1.5;
    j.createdAt = 1'700'000'000'000;
    j.worker = "wkr_0123456789abcdef";
    j.error = "none";
    j.errorEstimate = 0.01;
    j.warnings = {"a warning"};
    j.labels = {{"shot", "010"}};
    j.batch = "batch_0123456789abcdef";
    j.frame = 4;
    j.interactive = true;
    j.camera = InteractiveCamera{2, std::nullopt, 0.5, {}};
    j.view = nullptr;
    j.links = JobLinks::of(j.id);
    j.links.camera = j.links.self + "/camera";
    j.links.frame = j.links.self + "/frame";
    j.links.preview = j.links.self + "/preview.png";
    j.links.resultExr = j.links.self + "/result.exr";
    j.links.resultPng = j.links.self + "/result.png";
    return j;
}

Batch fullBatch() {
    Batch b;
    b.id = "batch_0123456789abcdef";
    b.name = "turntable";
    b.scene = std::string(64, 'b');
    b.state = BatchState::kPartial;
    b.labels = {{"project", "demo"}};
    b.owner = "studio";
    b.settings = {{"passes", 4}};
    b.frames = 2;
    b.jobs = std::vector<std::string>{"job_0000000000000001", "job_0000000000000002"};
    b.counts = {{JobState::kDone, 1}, {JobState::kFailed, 1}};
    b.passes = 6;
    b.passesTotal = 8;
    b.progress = 0.75;
    b.createdAt = 5;
    b.cancelledAt = 9;
    b.links = BatchLinks::of(b.id);
    return b;
}

TEST(JobContract, ViewsWriteEveryFieldAndRoundTrip) {
    const Job j = fullJob();
    EXPECT_EQ(keysOf(j.toJson()), fieldsOf<Job>());
    EXPECT_EQ(keysOf(j.toJson()["links"]), fieldsOf<JobLinks>());
    EXPECT_EQ(Job::fromJson(j.toJson()).toJson(), j.toJson());
    EXPECT_EQ(j.links.events, "/api/v1/jobs/job_0123456789abcdef/events");

    const Batch b = fullBatch();
    EXPECT_EQ(keysOf(b.toJson()), fieldsOf<Batch>());
    EXPECT_EQ(keysOf(b.toJson()["links"]), fieldsOf<BatchLinks>());
    EXPECT_EQ(Batch::fromJson(b.toJson()).toJson(), b.toJson());
    EXPECT_EQ(b.toJson()["counts"]["queued"], 0) << "every state is counted on the wire";
    EXPECT_EQ(b.links.jobs, "/api/v1/jobs?batch=batch_0123456789abcdef");

    BatchResults r{b.id, b.state, b.links.zip, {{0, "job_0000000000000001", JobState::kDone, "frame-00000.exr",
                                                 "/api/v1/jobs/job_0000000000000001/result.exr", std::nullopt}}};
    EXPECT_EQ(keysOf(r.toJson()), fieldsOf<BatchResults>());
    EXPECT_EQ(keysOf(r.toJson()["frames"][0]), fieldsOf<BatchResultFrame>());
    EXPECT_EQ(BatchResults::fromJson(r.toJson()).toJson(), r.toJson());
}

TEST(JobContract, AJobThatIsNotInteractiveHasNoCameraOrView) {
    Job j = fullJob();
    j.interactive = false;
    j.camera.reset();
    j.view.reset();
    j.labels.clear();
    j.links = JobLinks::of(j.id);
    const nlohmann::json out = j.toJson();
    EXPECT_FALSE(out.contains("camera"));
    EXPECT_FALSE(out.contains("view"));
    EXPECT_TRUE(out["labels"].is_object() && out["labels"].empty()) << out["labels"];
    EXPECT_EQ(keysOf(out["links"]), (std::set<std::string>{"self", "events"}));
    const Job back = Job::fromJson(out);
    EXPECT_FALSE(back.camera);
    EXPECT_FALSE(back.view);
    EXPECT_FALSE(back.links.resultExr);
}

TEST(JobContract, ViewsAreStrict) {
    nlohmann::json j = fullJob().toJson();
    j["colour"] = "red";
    EXPECT_EQ(refusal([&] { Job::fromJson(j); }), "unknown_field ");
    j = fullJob().toJson();
    j["links"]["download"] = "/x";
    EXPECT_EQ(refusal([&] { Job::fromJson(j); }), "unknown_field /links");
    for (const char* key : {"id", "state", "passesTotal", "links", "interactive", "settings"}) {
        j = fullJob().toJson();
        j.erase(key);
        EXPECT_EQ(refusal([&] { Job::fromJson(j); }), std::string("missing_field /") + key);
    }
    j = fullJob().toJson();
    j["state"] = "partial";
    EXPECT_EQ(refusal([&] { Job::fromJson(j); }), "out_of_range /state") << "a batch state is no job state";
    j = fullJob().toJson();
    j["passes"] = "2";
    EXPECT_EQ(refusal([&] { Job::fromJson(j); }), "wrong_type /passes");

    nlohmann::json b = fullBatch().toJson();
    b["counts"]["paused"] = 1;
    EXPECT_EQ(refusal([&] { Batch::fromJson(b); }), "unknown_field /counts/paused");
    b = fullBatch().toJson();
    b["links"].erase("zip");
    EXPECT_EQ(refusal([&] { Batch::fromJson(b); }), "missing_field /links/zip");
    b = fullBatch().toJson();
    b["jobs"][1] = 7;
    EXPECT_EQ(refusal([&] { Batch::fromJson(b); }), "wrong_type /jobs/1");
}

TEST(JobContract, CreateBodiesRoundTripAndWriteOnlyWhatIsGiven) {
    JobCreate job;
    job.scene = std::string(64, 'c');
    EXPECT_EQ(job.toJson(), (nlohmann::json{{"scene", job.scene}, {"settings", nlohmann::json::object()}}));
    job.priority = -4;
    job.name = "n";
    job.labels = {{"k", "v"}};
    job.interactive = true;
    EXPECT_EQ(keysOf(job.toJson()), fieldsOf<JobCreate>());
    const JobCreate back = JobCreate::fromJson(job.toJson());
    EXPECT_EQ(back.toJson(), job.toJson());
    EXPECT_EQ(back.priorityOrDefault(), -4);
    EXPECT_EQ(JobCreate::fromJson({{"scene", job.scene}}).priorityOrDefault(), 0);

    BatchCreate batch;
    batch.scene = job.scene;
    for (const FrameSpec& frames : {FrameSpec{FrameSpec::Cameras{true, {}}, std::nullopt, std::nullopt},
                                    FrameSpec{FrameSpec::Cameras{false, {0, 2, 2}}, std::nullopt, std::nullopt},
                                    FrameSpec{std::nullopt, std::vector<FrameSpec::Transform>{FrameSpec::Transform{}},
                                              std::nullopt},
                                    FrameSpec{std::nullopt, std::nullopt, FrameSpec::Animation{0.0, 1.0, 24.0, 1}},
                                    FrameSpec{std::nullopt, std::nullopt,
                                              FrameSpec::Animation{std::nullopt, std::nullopt, 2.0, std::nullopt}}}) {
        batch.frames = frames;
        EXPECT_EQ(BatchCreate::fromJson(batch.toJson()).toJson(), batch.toJson()) << batch.toJson();
    }
    EXPECT_EQ(batch.toJson()["frames"], (nlohmann::json{{"animation", {{"fps", 2.0}}}}));
    EXPECT_EQ(BatchCreate::fromJson(batch.toJson()).frames.animation->indexOrAll(), -1);
    EXPECT_EQ((FrameSpec{FrameSpec::Cameras{true, {}}, std::nullopt, std::nullopt}.toJson()),
              (nlohmann::json{{"cameras", "all"}}));
}

TEST(JobContract, CreateBodiesAreRefusedByPointer) {
    const std::string scene(64, 'd');
    auto job = [&](nlohmann::json extra) {
        nlohmann::json j = {{"scene", scene}};
        j.update(extra);
        return refusal([&] { JobCreate::fromJson(j); });
    };
    EXPECT_EQ(job(nlohmann::json::object()), "");
    EXPECT_EQ(job({{"colour", "red"}}), "unknown_field ");
    EXPECT_EQ(job({{"scene", nullptr}}), "missing_field /scene");
    EXPECT_EQ(job({{"scene", 12}}), "wrong_type /scene");
    EXPECT_EQ(job({{"scene", std::string(65, 'a')}}), "out_of_range /scene");
    EXPECT_EQ(job({{"priority", 101}}), "out_of_range /priority");
    EXPECT_EQ(job({{"priority", "high"}}), "wrong_type /priority");
    EXPECT_EQ(job({{"name", std::string(201, 'n')}}), "out_of_range /name");
    EXPECT_EQ(job({{"settings", 5}}), "invalid_settings /settings");
    EXPECT_EQ(job({{"settings", nullptr}}), "invalid_settings /settings");
    EXPECT_EQ(job({{"interactive", nullptr}}), "wrong_type /interactive") << "present means a boolean";
    EXPECT_EQ(job({{"labels", {{"bad key", "v"}}}}), "invalid_label /labels/bad key");
    EXPECT_EQ(job({{"labels", {{"k", 1}}}}), "wrong_type /labels/k");
    EXPECT_EQ(job({{"labels", {{"k", std::string(257, 'v')}}}}), "invalid_label /labels/k");
    nlohmann::json many = nlohmann::json::object();
    for (int i = 0; i < 33; ++i) many["k" + std::to_string(i)] = "v";
    EXPECT_EQ(job({{"labels", many}}), "too_many_labels /labels");
    try {
        JobCreate::fromJson({{"scene", scene}, {"colour", 1}, {"size", 2}});
        ADD_FAILURE() << "unknown fields accepted";
    } catch (const ContractError& e) {
        EXPECT_EQ(e.details(), (nlohmann::json{{"fields", {"/colour", "/size"}}})) << "every unknown field, by pointer";
        EXPECT_EQ(e.httpStatus(), 400);
    }

    auto frames = [&](nlohmann::json f) {
        return refusal([&] { BatchCreate::fromJson({{"scene", scene}, {"frames", f}}); });
    };
    EXPECT_EQ(refusal([&] { BatchCreate::fromJson({{"scene", scene}}); }), "missing_field /frames");
    EXPECT_EQ(refusal([&] {
                  BatchCreate::fromJson({{"scene", scene}, {"frames", {{"cameras", "all"}}}, {"interactive", true}});
              }),
              "unknown_field ")
        << "interactive is a job's alone";
    EXPECT_EQ(frames({{"cameras", "all"}, {"transforms", {}}}), "invalid_frames /frames");
    EXPECT_EQ(frames({{"lights", 1}}), "invalid_frames /frames");
    EXPECT_EQ(frames({{"cameras", "some"}}), "wrong_type /frames/cameras");
    EXPECT_EQ(frames({{"cameras", {0, 1.5}}}), "wrong_type /frames/cameras/1");
    EXPECT_EQ(frames({{"transforms", {{1, 2, 3}}}}), "wrong_type /frames/transforms/0");
    nlohmann::json m = nlohmann::json::array();
    for (int i = 0; i < 16; ++i) m.push_back(i == 5 ? nlohmann::json("x") : nlohmann::json(i));
    EXPECT_EQ(frames({{"transforms", {m}}}), "wrong_type /frames/transforms/0/5");
    EXPECT_EQ(frames({{"animation", {{"start", 0}}}}), "missing_field /frames/animation/fps");
    EXPECT_EQ(frames({{"animation", {{"fps", 24}, {"speed", 2}}}}), "unknown_field /frames/animation");
    EXPECT_EQ(frames({{"animation", {{"fps", 24}, {"index", -2}}}}), "out_of_range /frames/animation/index");
    EXPECT_EQ(frames({{"animation", {{"fps", "24"}}}}), "wrong_type /frames/animation/fps");
    EXPECT_EQ(frames({{"animation", 3}}), "wrong_type /frames/animation");
}

}  // namespace
}  // namespace pf::api
