// server/store/stored_zip.cpp: the archive it streams is read back by Python's zipfile
// (an independent reader), names, bytes and CRCs intact.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "store/stored_zip.h"
#include "support/test_paths.h"

namespace pf::server {
namespace {

TEST(StoredZip, PythonsZipfileReadsWhatItWrites) {
    const auto dir = test::scratchDir("stored-zip");
    std::string archive;
    int chunks = 0;
    StoredZip zip(
        [&](std::string_view bytes) {
            archive.append(bytes);
            ++chunks;
            return true;
        },
        1'765'000'000);
    std::string big(100'000, '\0');
    for (size_t i = 0; i < big.size(); ++i) big[i] = char(i * 7 + 3);
    ASSERT_TRUE(zip.add("frame-00000.exr", "v/1\x01 first"));
    ASSERT_TRUE(zip.add("frame-00001.exr", big));
    ASSERT_TRUE(zip.add("empty.txt", ""));
    ASSERT_TRUE(zip.finish());
    EXPECT_EQ(zip.bytesWritten(), archive.size());
    EXPECT_GE(chunks, 7) << "written entry by entry, not as one buffer";
    std::ofstream(dir / "out.zip", std::ios::binary).write(archive.data(), std::streamsize(archive.size()));
    std::ofstream(dir / "big.bin", std::ios::binary).write(big.data(), std::streamsize(big.size()));
    const std::string script =
        "import sys, zipfile\n"
        "z = zipfile.ZipFile(sys.argv[1])\n"
        "assert z.testzip() is None\n"
        "assert z.namelist() == ['frame-00000.exr', 'frame-00001.exr', 'empty.txt'], z.namelist()\n"
        "assert z.read('frame-00000.exr') == b'v/1\\x01 first'\n"
        "assert z.read('frame-00001.exr') == open(sys.argv[2], 'rb').read()\n"
        "assert z.read('empty.txt') == b''\n"
        "assert all(i.compress_type == zipfile.ZIP_STORED for i in z.infolist())\n"
        "assert z.infolist()[0].date_time[0] == 2025\n";
    std::ofstream(dir / "check.py") << script;
    const std::string command = "python3 " + (dir / "check.py").string() + " " + (dir / "out.zip").string() + " " +
                                (dir / "big.bin").string();
    EXPECT_EQ(std::system(command.c_str()), 0);
}

TEST(StoredZip, KnowsTheClassicFormatsLimits) {
    EXPECT_TRUE(StoredZip::fits(10'000, 3'000'000'000ull, 150'000));
    EXPECT_FALSE(StoredZip::fits(70'000, 1000, 1000));
    EXPECT_FALSE(StoredZip::fits(2, 4'300'000'000ull, 30));
}

}  // namespace
}  // namespace pf::server
