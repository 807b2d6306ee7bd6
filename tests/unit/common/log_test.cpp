// The logger's two formats: JSON lines that parse (escaping, fields, time) and the
// text lines a terminal shows; tokens masked in both.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "common/log.h"

namespace pf::log {
namespace {

nlohmann::json parsed(const Record& r) {
    const std::string line = formatJson(r);
    EXPECT_EQ(line.find('\n'), std::string::npos) << "one object a line: " << line;
    return nlohmann::json::parse(line);  // throws (fails the test) when it is not JSON
}

// Restores the logger's settings after a test changes them.
struct LoggerState {
    Level level = log::level();
    Format format = log::format();
    ~LoggerState() {
        setLevel(level);
        setFormat(format);
    }
};

}  // namespace

TEST(Log, JsonLineHasTimeLevelComponentMessageAndFields) {
    const Record r{1'700'000'000'123, Level::kWarn, "worker", "lease lost",
                   {{"job", "job_0123456789abcdef"}, {"lease", "lease_abc"}, {"passes", 7}, {"seconds", 0.25},
                    {"resumed", true}}};
    const nlohmann::json j = parsed(r);
    EXPECT_EQ(j["time"], "2023-11-14T22:13:20.123Z");
    EXPECT_EQ(j["level"], "warn");
    EXPECT_EQ(j["component"], "worker");
    EXPECT_EQ(j["message"], "lease lost");
    EXPECT_EQ(j["job"], "job_0123456789abcdef");
    EXPECT_EQ(j["lease"], "lease_abc");
    EXPECT_EQ(j["passes"], 7);
    EXPECT_DOUBLE_EQ(j["seconds"].get<double>(), 0.25);
    EXPECT_EQ(j["resumed"], true);
    EXPECT_EQ(j.size(), 9u);
}

TEST(Log, JsonEscapesQuotesBackslashesControlsAndBadUtf8) {
    const std::string nasty = std::string("say \"hi\"\\ path\nline2\ttab\r\x01\x1f\x7f end ") +
                              "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80 bad:\xff\xc3 overlong:\xc0\xaf "
                              "surrogate:\xed\xa0\x80";
    const Record r{0, Level::kInfo, "x\"y", nasty, {{"path", nasty}, {"k\"ey\n", "v"}}};
    const nlohmann::json j = parsed(r);
    const std::string want = std::string("say \"hi\"\\ path\nline2\ttab\r\x01\x1f\x7f end ") +
                             "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80 bad:\xef\xbf\xbd\xef\xbf\xbd overlong:" +
                             "\xef\xbf\xbd\xef\xbf\xbd surrogate:\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd";
    EXPECT_EQ(j["message"], want);
    EXPECT_EQ(j["path"], want);
    EXPECT_EQ(j["component"], "x\"y");
    EXPECT_EQ(j["k\"ey\n"], "v");
    EXPECT_EQ(j["time"], "1970-01-01T00:00:00.000Z");
    // Control characters are escaped, never raw, in the line itself.
    const std::string line = formatJson(r);
    for (char c : line) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << line;
}

TEST(Log, NonFiniteNumbersAreNullAndReservedKeysAreRenamed) {
    const Record r{0, Level::kError, "server", "m",
                   {{"nan", std::numeric_limits<double>::quiet_NaN()},
                    {"inf", std::numeric_limits<double>::infinity()},
                    {"message", "not the message"},
                    {"big", int64_t(1) << 40}}};
    const nlohmann::json j = parsed(r);
    EXPECT_TRUE(j["nan"].is_null());
    EXPECT_TRUE(j["inf"].is_null());
    EXPECT_EQ(j["message"], "m");
    EXPECT_EQ(j["field_message"], "not the message");
    EXPECT_EQ(j["big"], int64_t(1) << 40);
    EXPECT_EQ(j["level"], "error");
}

TEST(Log, Rfc3339IsUtcWithMilliseconds) {
    EXPECT_EQ(rfc3339(0), "1970-01-01T00:00:00.000Z");
    EXPECT_EQ(rfc3339(951'782'400'000 + 999), "2000-02-29T00:00:00.999Z");
    EXPECT_EQ(rfc3339(-1), "1969-12-31T23:59:59.999Z");
    EXPECT_EQ(rfc3339(4'102'444'799'000), "2099-12-31T23:59:59.000Z");
}

TEST(Log, TextLineIsTheTerminalFormatWithFieldsAppended) {
    const Record r{0, Level::kInfo, "worker", "leased a job",
                   {{"job", "job_1"}, {"startPass", 3}, {"note", "two words"}, {"empty", ""}}};
    EXPECT_EQ(formatText(r),
              "photonfarm [info] worker: leased a job job=job_1 startPass=3 note=\"two words\" empty=\"\"");
    EXPECT_EQ(formatText({0, Level::kDebug, "", "no component", {}}), "photonfarm [debug] no component");
}

TEST(Log, BearerTokensAreMasked) {
    EXPECT_EQ(redactTokens("Authorization: Bearer s3cr3t-token.x next"), "Authorization: Bearer [redacted] next");
    EXPECT_EQ(redactTokens("bearer abc,bearer def"), "bearer [redacted],bearer [redacted]");
    EXPECT_EQ(redactTokens("a Bearer"), "a Bearer");
    EXPECT_EQ(redactTokens("no tokens here"), "no tokens here");
}

TEST(Log, ParseFormatTakesTextOrJsonOnly) {
    EXPECT_EQ(parseFormat("json"), Format::kJson);
    EXPECT_EQ(parseFormat("text"), Format::kText);
    EXPECT_FALSE(parseFormat("JSON"));
    EXPECT_FALSE(parseFormat(""));
}

TEST(Log, WriteInJsonSplitsTheComponentAndMasksTokensInFields) {
    LoggerState restore;
    setLevel(Level::kInfo);
    setFormat(Format::kJson);
    testing::internal::CaptureStderr();
    write(Level::kInfo, "EglContext: found 1 EGL device(s)");
    info("worker", "token check", {{"header", "Bearer worker-secret"}});
    debug("worker", "below the level: not written");
    write(Level::kWarn, "no component here");
    const std::string out = testing::internal::GetCapturedStderr();
    std::vector<nlohmann::json> lines;
    size_t start = 0;
    for (size_t end; (end = out.find('\n', start)) != std::string::npos; start = end + 1)
        lines.push_back(nlohmann::json::parse(out.substr(start, end - start)));
    ASSERT_EQ(lines.size(), 3u) << out;
    EXPECT_EQ(lines[0]["component"], "EglContext");
    EXPECT_EQ(lines[0]["message"], "found 1 EGL device(s)");
    EXPECT_EQ(lines[1]["header"], "Bearer [redacted]");
    EXPECT_EQ(out.find("worker-secret"), std::string::npos);
    EXPECT_EQ(lines[2]["component"], "photonfarm");
    EXPECT_EQ(lines[2]["level"], "warn");
    const std::string time = lines[0]["time"];
    EXPECT_EQ(time.size(), 24u);
    EXPECT_EQ(time.back(), 'Z');
}

}  // namespace pf::log
