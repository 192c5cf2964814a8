// The YAML loading rules every loader shares: regular files only, a size
// limit, no duplicate keys, integers where integers are meant.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <string>
#include <vector>

#include "hilbench/config/config_error.hpp"
#include "hilbench/config/file_memo.hpp"
#include "hilbench/testing/temp_dir.hpp"

using namespace hilbench::config;

using TempDir = hilbench::testing::TempDir;

TEST(ConfigLoad, DuplicateKeysNameBothLines) {
    TempDir d;
    const auto p = d.file("a.yaml", "a: 1\nb:\n  x: 1\n  y: 2\n  x: 3\n");
    try {
        load_yaml_file(p);
        FAIL() << "accepted a duplicate key";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.line(), 5);
        EXPECT_EQ(e.key(), "x");
        EXPECT_NE(std::string(e.what()).find("already given on line 3"), std::string::npos) << e.what();
    }
    // Inside lists too.
    EXPECT_THROW(load_yaml_file(d.file("b.yaml", "l:\n  - {k: 1, k: 2}\n")), ConfigError);
    EXPECT_NO_THROW(load_yaml_file(d.file("c.yaml", "l:\n  - {k: 1}\n  - {k: 2}\n")));
}

TEST(ConfigLoad, OnlyRegularFilesOfBoundedSize) {
    TempDir d;
    EXPECT_NE(regular_file_problem(d.path).find("directory"), std::string::npos);
    const std::string fifo = d.path + "/fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_NE(regular_file_problem(fifo).find("FIFO"), std::string::npos);
    EXPECT_THROW(load_yaml_file(fifo), ConfigError);  // and returns: no blocking open
    EXPECT_NE(regular_file_problem(d.path + "/none").find("cannot open"), std::string::npos);
    std::string big(static_cast<std::size_t>(kMaxConfigFileBytes) + 1, '#');
    try {
        load_yaml_file(d.file("big.yaml", big));
        FAIL() << "accepted an oversized file";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("at most"), std::string::npos);
    }
    EXPECT_EQ(regular_file_problem(d.file("ok.yaml", "a: 1\n")), "");
}

TEST(ConfigRead, IntegersRefuseFractionsAndExponents) {
    const YAML::Node n = YAML::Load("a: 2\nb: 2.5\nc: 2.0\nd: 2e0\ne: -3\nf: 7\n");
    const NumberSpec spec{"a", "", -10, 10, true, 0};
    EXPECT_EQ(read_integer(n, spec, "f.yaml"), 2);
    for (const char* k : {"b", "c", "d"}) {
        NumberSpec s = spec;
        s.key = k;
        EXPECT_THROW(read_integer(n, s, "f.yaml"), ConfigError) << k;
    }
    NumberSpec e = spec;
    e.key = "e";
    EXPECT_EQ(read_integer(n, e, "f.yaml"), -3);
    NumberSpec f = spec;
    f.key = "f";
    f.max = 5;
    EXPECT_THROW(read_integer(n, f, "f.yaml"), ConfigError);  // the range still applies
    NumberSpec missing{"zz", "", 0, 10, false, 4};
    EXPECT_EQ(read_integer(n, missing, "f.yaml"), 4);
}

TEST(ConfigText, PrintableUtf8Only) {
    EXPECT_EQ(printable_text_problem("roll error bound"), "");
    EXPECT_EQ(printable_text_problem("Regelfehler \xc2\xb0"), "");  // a degree sign
    EXPECT_NE(printable_text_problem("a\x01" "b").find("control character 0x01 at position 1"), std::string::npos);
    EXPECT_NE(printable_text_problem("tab\there").find("control character"), std::string::npos);
    EXPECT_NE(printable_text_problem("bad \xc3").find("invalid UTF-8"), std::string::npos);  // truncated
    EXPECT_NE(printable_text_problem("bad \xff").find("invalid UTF-8"), std::string::npos);
    EXPECT_NE(printable_text_problem("over \xc0\xaf").find("invalid UTF-8"), std::string::npos);  // overlong
}

// FileMemo (file_memo.hpp): a loader's result kept with the text it came
// from. The same text is not parsed again, wherever it lies; a changed text
// or a parse that threw is.
TEST(FileMemo, ParsesEachTextOnceAndAnEditedFileAgain) {
    TempDir d;
    const auto a = d.file("a.yaml", "k: 1\n");
    const auto b = d.file("b.yaml", "k: 1\n");
    FileMemo<int> memo;
    int parses = 0;
    const auto parse = [&parses](const YAML::Node& root, const std::string&) {
        ++parses;
        return root["k"].as<int>();
    };
    EXPECT_EQ(memo.load(a, parse), 1);
    EXPECT_EQ(memo.load(a, parse), 1);
    EXPECT_EQ(parses, 1) << "the same text was parsed again";
    EXPECT_EQ(memo.hits(), 1);
    EXPECT_EQ(memo.load(b, parse), 1);
    EXPECT_EQ(parses, 1) << "the same text in another file was parsed again";
    d.file("a.yaml", "k: 2\n");
    EXPECT_EQ(memo.load(a, parse), 2) << "an edited file must be parsed again";
    EXPECT_EQ(parses, 2);
    EXPECT_EQ(memo.load(b, parse), 1) << "the other file still has the first text";
    EXPECT_EQ(parses, 2);
}

TEST(FileMemo, KeepsNothingOfAFailedParseAndReportsReadErrors) {
    TempDir d;
    const auto a = d.file("a.yaml", "k: x\n");
    FileMemo<int> memo;
    int parses = 0;
    const auto parse = [&parses](const YAML::Node& root, const std::string& p) {
        ++parses;
        if (!root["k"].IsScalar() || root["k"].as<std::string>() == "x") throw ConfigError(p, 1, 4, "k", "not a number");
        return 0;
    };
    for (int i = 0; i < 2; ++i) EXPECT_THROW(memo.load(a, parse), ConfigError);
    EXPECT_EQ(parses, 2) << "a failed parse was kept";
    EXPECT_EQ(memo.hits(), 0);
    const auto b = d.file("b.yaml", "k: x\n");
    try {
        memo.load(b, parse);
        FAIL() << "a bad file loaded";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), b) << "the error of the same bad text elsewhere must name its own file";
    }
    try {
        memo.load(d.path + "/missing.yaml", parse);
        FAIL() << "a missing file loaded";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos) << e.what();
    }
    d.file("dup.yaml", "k: 1\nk: 2\n");
    EXPECT_THROW(memo.load(d.path + "/dup.yaml", parse), ConfigError) << "load_yaml_file's rules apply";
}

TEST(FileMemo, HoldsAFewEntriesAndDropsTheOldest) {
    TempDir d;
    FileMemo<int> memo;
    int parses = 0;
    const auto parse = [&parses](const YAML::Node& root, const std::string&) {
        ++parses;
        return root["k"].as<int>();
    };
    std::vector<std::string> paths;
    for (int i = 0; i < 6; ++i) paths.push_back(d.file("f" + std::to_string(i) + ".yaml", "k: " + std::to_string(i) + "\n"));
    for (const auto& p : paths) (void)memo.load(p, parse);
    EXPECT_EQ(parses, 6);
    EXPECT_EQ(memo.load(paths[5], parse), 5);  // the newest is kept
    EXPECT_EQ(parses, 6);
    EXPECT_EQ(memo.load(paths[0], parse), 0);  // the oldest was dropped
    EXPECT_EQ(parses, 7);
}
