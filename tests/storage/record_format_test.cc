// The one record format (dlc/storage/record_format.h): the text the writer makes, line for
// line; every double back bit for bit; every refusal naming the line, through the caller's
// own exception.
#include "dlc/storage/record_format.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/record_fixtures.h"
#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;
using test::Bits;
using test::FromBits;

// The caller's exception: what a reader of "demo.rec" throws.
struct DemoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

RecordReader::Refusal Demo() {
  return [](const std::string& problem) {
    throw DemoError("demo.rec: " + problem + "; write it again");
  };
}

// What reading `text` with `read` refuses, or "" when it reads.
template <typename Read>
std::string Refusal(const std::string& text, const Read& read, int first_line = 1) {
  RecordReader reader(text, Demo(), first_line);
  try {
    read(reader);
  } catch (const DemoError& e) {
    return e.what();
  }
  return "";
}

// The values' bytes as the layout says (tests/support/record_fixtures.h).
std::string LittleEndianBytes(const std::vector<double>& values) {
  return test::LittleEndianBytes(
      Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size())));
}

TEST(RecordWriterTest, WritesOneItemALineWithLosslessNumbersAndVectorsAsTheirBytes) {
  RecordWriter out;
  out.Comment("for a human");
  out.Header("demo", 3);
  out.Field("count", 12);
  out.Field("session", int64_t{4611686018427387905});  // beyond a double's 53 bits
  out.Field("real", 0.1);
  out.Field("word", std::string("lockstep"));
  out.Field("mixed", 0, "exit", -7, -0.0);
  out.Vector("column", (Eigen::VectorXd(2) << 1.0, 1.0 / 3.0).finished());
  out.Flags("held", {0, 1});
  out.Vector("empty", Eigen::VectorXd());
  EXPECT_EQ(out.text(),
            "# for a human\n"
            "demo 3\n"
            "count 12\n"
            "session 4611686018427387905\n"
            "real 0x1.999999999999ap-4\n"
            "word lockstep\n"
            "mixed 0 exit -7 -0x0p+0\n"
            "column 2 binary64\n" +
                LittleEndianBytes({1.0, 1.0 / 3.0}) +
                "\n"
                "held 2 binary64\n" +
                LittleEndianBytes({0.0, 1.0}) +
                "\n"
                "empty 0 binary64\n"
                "\n");
  const std::string checksummed = out.Checksummed();
  EXPECT_EQ(checksummed, WithChecksum(out.text()));
  EXPECT_EQ(VerifyChecksum(checksummed).body, out.text());
}

TEST(RecordReaderTest, EveryDoubleComesBackBitForBitWhereverItStands) {
  const Eigen::VectorXd awkward =
      (Eigen::VectorXd(8) << -0.0, std::numeric_limits<double>::denorm_min(),
       std::numeric_limits<double>::infinity(), FromBits(0xfff0000000000123ull),
       FromBits(0x7ff8000000000001ull), 1e300, 1.0 / 3.0,
       FromBits(0x3ff00000000a0a0aull))  // bytes that are newlines
          .finished();
  RecordWriter out("demo", 1);
  out.Field("nan_then_more", FromBits(0x7ff0000000000abcull), 5, "tail");
  out.Vector("column", awkward);
  out.Flags("held", {1, 0, 1});
  for (Eigen::Index k = 0; k < awkward.size(); ++k) out.Field("real", awkward(k));
  RecordReader in(out.text(), Demo());
  in.Header("demo", 1, "a demo file");
  RecordLine first = in.Item("nan_then_more");
  EXPECT_EQ(Bits(first.Real()), 0x7ff0000000000abcull);  // a NaN is two words, one number
  EXPECT_EQ(first.Integer(), 5);
  first.ExpectWord("tail");
  first.ExpectEnd();
  const Eigen::VectorXd column = in.Vector("column");
  ASSERT_EQ(column.size(), awkward.size());
  EXPECT_EQ(in.Flags("held"), (std::vector<std::int8_t>{1, 0, 1}));
  EXPECT_EQ(in.line(), 6);  // header, nan_then_more, column and its values, held and its values
  for (Eigen::Index k = 0; k < awkward.size(); ++k) {
    EXPECT_EQ(Bits(column(k)), Bits(awkward(k))) << k;
    EXPECT_EQ(Bits(in.Real("real")), Bits(awkward(k))) << k;
  }
  in.ExpectEnd();
  EXPECT_FALSE(in.Next().has_value());
}

TEST(RecordReaderTest, EveryRefusalNamesTheLineThroughTheCallersException) {
  const std::string text = "demo 1\nsteps 4\ninput 2 binary64\n" + LittleEndianBytes({1.0, 2.0}) +
                           "\nend\n";
  EXPECT_EQ(Refusal(text,
                    [](RecordReader& in) {
                      in.Header("demo", 1, "a demo file");
                      in.Count("steps");
                      in.Count("steps");
                    }),
            "demo.rec: line 3: expected 'steps <n>', got 'input 2 binary64'; write it again");
  const auto steps_then_input = [](RecordReader& in) {
    in.Count("steps");
    in.Vector("input");
  };
  // A vector as the former layout wrote it (its values as text lines after "input <n>").
  EXPECT_EQ(Refusal("steps 4\ninput 1\n0x1p+0\n", steps_then_input),
            "demo.rec: line 2: 'input 1' ends before 'binary64'; write it again");
  // Values cut off, or fewer than the line says (the newline after them missing).
  const std::string values = LittleEndianBytes({1.0, 2.0});
  EXPECT_EQ(Refusal("steps 4\ninput 2 binary64\n" + values.substr(0, 12), steps_then_input),
            "demo.rec: line 3: truncated: input's 2 values are cut off; write it again");
  EXPECT_EQ(Refusal("steps 4\ninput 1 binary64\n" + values + "\n", steps_then_input),
            "demo.rec: line 3: input's 1 values are not followed by a newline (not as many as "
            "it says?); write it again");
  EXPECT_EQ(Refusal("steps 4\nheld 1 binary64\n" + LittleEndianBytes({0.5}) + "\n",
                    [](RecordReader& in) {
                      in.Count("steps");
                      in.Flags("held");
                    }),
            "demo.rec: line 3: held flags are 0 or 1; write it again");
  // A record that is one block of a larger file numbers its lines as the file does.
  EXPECT_THAT(Refusal(
                  "steps -1\n", [](RecordReader& in) { in.Count("steps"); }, 12),
              HasSubstr("line 12: bad steps '-1' (not a count from 0 to 100000000)"));
  EXPECT_THAT(Refusal("steps 4 5\n", [](RecordReader& in) { in.Count("steps"); }),
              HasSubstr("line 1: unexpected '5' in 'steps 4 5'"));
  EXPECT_THAT(Refusal("steps 4\n",
                      [](RecordReader& in) {
                        in.Count("steps");
                        in.Vector("input");
                      }),
              HasSubstr("line 2: truncated: the record ends before 'input <n> binary64'"));
  EXPECT_THAT(Refusal("steps 4\nextra\n",
                      [](RecordReader& in) {
                        in.Count("steps");
                        in.ExpectEnd();
                      }),
              HasSubstr("line 2: unexpected data after the last item: 'extra'"));
  EXPECT_EQ(Refusal("axis -1\n", [](RecordReader& in) { in.Item("axis").Integer(); }), "");
  EXPECT_THAT(Refusal("axis one\n", [](RecordReader& in) { in.Item("axis").Integer(); }),
              HasSubstr("line 1: bad axis 'one' (not an integer)"));
  EXPECT_THAT(Refusal("completed 3 exits 0\n",
                      [](RecordReader& in) {
                        RecordLine line = in.Item("completed");
                        line.Integer();
                        line.ExpectWord("exit");
                      }),
              HasSubstr("line 1: expected 'exit', got 'exits'"));
}

// Records one after the other (a journal's blocks): each one's end found through values that
// hold the bytes "\nend\n", and a record cut anywhere found to have none.
TEST(FindRecordEndTest, FindsEachRecordsEndThroughItsVectorsBytes) {
  RecordWriter first;
  first.Field("rep", 1);
  // 0x0a = newline, 0x65 0x6e 0x64 = "end": the values hold the line "end".
  first.Vector("output", (Eigen::VectorXd(2) << FromBits(0x0a646e650a000000ull), 2.0).finished());
  first.Vector("none", Eigen::VectorXd());
  RecordWriter second;
  second.Field("rep", 2);
  const std::string a = first.Checksummed();
  const std::string b = second.Checksummed();
  ASSERT_NE(a.find("\nend\n"), a.size() - 5);  // the values hold one before the last
  const std::string text = a + b;
  const std::optional<RecordExtent> one = FindRecordEnd(text);
  ASSERT_TRUE(one);
  EXPECT_EQ(one->bytes, a.size());
  EXPECT_EQ(one->lines, 7);  // rep, output and its values, none and its values, checksum, end
  const std::optional<RecordExtent> two = FindRecordEnd(std::string_view(text).substr(one->bytes));
  ASSERT_TRUE(two);
  EXPECT_EQ(two->bytes, b.size());
  EXPECT_EQ(two->lines, 3);
  for (std::size_t cut = 0; cut < a.size(); ++cut) {
    EXPECT_FALSE(FindRecordEnd(std::string_view(a).substr(0, cut))) << "cut at " << cut;
  }
}

TEST(RecordReaderTest, AHeaderOfAnotherVersionOrFormatIsNamedAsSuch) {
  const auto header = [](RecordReader& in) { in.Header("demo", 2, "a demo file"); };
  EXPECT_EQ(Refusal("demo 2\n", header), "");
  EXPECT_THAT(Refusal("demo 1\n", header),
              HasSubstr("line 1: unsupported format 'demo 1' (this build reads 'demo 2')"));
  EXPECT_THAT(Refusal("other 2\n", header),
              HasSubstr("line 1: not a demo file (expected the header 'demo 2')"));
  EXPECT_THAT(Refusal("", header),
              HasSubstr("line 1: truncated: the record ends before the header 'demo 2'"));
}

TEST(RecordReaderTest, CommentsAndEmptyLinesAreReadOverOnlyWhereAllowed) {
  const std::string text = "# a note\ndemo 1\n\n# another\naxes 2\n";
  RecordReader in(text, Demo());
  in.AllowComments();
  in.Header("demo", 1, "a demo file");
  EXPECT_EQ(in.Count("axes"), 2);
  EXPECT_EQ(in.line(), 5);
  in.ExpectEnd();
  EXPECT_THAT(Refusal(text, [](RecordReader& strict) { strict.Header("demo", 1, "a demo file"); }),
              HasSubstr("line 1: not a demo file"));
}

TEST(RecordReaderTest, ARefusalThatReturnsIsALogicError) {
  RecordReader in("steps x\n", [](const std::string&) {});
  EXPECT_THROW(in.Count("steps"), std::logic_error);
}

TEST(RecordReaderTest, OpenChecksummedRefusesAnOlderHeaderBeforeTheChecksum) {
  const test::FreshDir dir(test::CurrentTestName());
  const std::string path = (dir / "demo.rec").string();
  const auto open = [&] {
    try {
      RecordReader::OpenChecksummed(path, "demo", 2, "a demo file", Demo());
    } catch (const DemoError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_FALSE(RecordReader::OpenChecksummed(path, "demo", 2, "a demo file", Demo()));
  RecordWriter out("demo", 2);
  out.Field("axes", 3);
  WriteFileAtomically(path, out.Checksummed());
  std::optional<RecordReader> in =
      RecordReader::OpenChecksummed(path, "demo", 2, "a demo file", Demo());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->Count("axes"), 3);
  in->ExpectEnd();
  std::ofstream(path, std::ios::trunc) << "demo 1\naxes 3\n";  // older: no checksum yet
  EXPECT_THAT(open(), HasSubstr("line 1: unsupported format 'demo 1'"));
  std::string changed = out.Checksummed();
  changed[changed.find('3')] = '4';
  std::ofstream(path, std::ios::trunc) << changed;
  EXPECT_THAT(open(), HasSubstr("corrupt: checksum"));
  std::ofstream(path, std::ios::trunc) << "";
  EXPECT_THAT(open(), HasSubstr("empty file"));
  std::filesystem::remove(path);
  std::filesystem::create_directory(path);
  EXPECT_THAT(open(), HasSubstr("demo.rec: not a regular file"));
}

}  // namespace
}  // namespace dlc
