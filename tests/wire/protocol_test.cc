#include "proto/wire/protocol.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "proto/wire/errors.h"

namespace mushy::wire {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

// Sets every field of `message` (recursively) to a distinct non-default value, so a field
// dropped or mangled by encode/decode shows as a difference.
void fill(Message& message, int depth) {
  const auto* descriptor = message.GetDescriptor();
  const auto* reflection = message.GetReflection();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* f = descriptor->field(i);
    if (f->real_containing_oneof() != nullptr) continue;  // the caller picks the payload
    const int n = f->is_repeated() ? 2 : 1;
    for (int k = 0; k < n; ++k) {
      const int v = 3 + i + 10 * k;
      switch (f->cpp_type()) {
        case FieldDescriptor::CPPTYPE_INT32:
          f->is_repeated() ? reflection->AddInt32(&message, f, -v)
                           : reflection->SetInt32(&message, f, -v);
          break;
        case FieldDescriptor::CPPTYPE_INT64:
          f->is_repeated() ? reflection->AddInt64(&message, f, -v)
                           : reflection->SetInt64(&message, f, -v);
          break;
        case FieldDescriptor::CPPTYPE_UINT32:
          f->is_repeated() ? reflection->AddUInt32(&message, f, v)
                           : reflection->SetUInt32(&message, f, v);
          break;
        case FieldDescriptor::CPPTYPE_UINT64:
          f->is_repeated() ? reflection->AddUInt64(&message, f, v)
                           : reflection->SetUInt64(&message, f, v);
          break;
        case FieldDescriptor::CPPTYPE_DOUBLE:
          f->is_repeated() ? reflection->AddDouble(&message, f, v + 0.125)
                           : reflection->SetDouble(&message, f, v + 0.125);
          break;
        case FieldDescriptor::CPPTYPE_FLOAT:
          f->is_repeated() ? reflection->AddFloat(&message, f, v + 0.5f)
                           : reflection->SetFloat(&message, f, v + 0.5f);
          break;
        case FieldDescriptor::CPPTYPE_BOOL:
          f->is_repeated() ? reflection->AddBool(&message, f, true)
                           : reflection->SetBool(&message, f, true);
          break;
        case FieldDescriptor::CPPTYPE_ENUM: {
          const auto* e = f->enum_type();
          const auto* value = e->value(e->value_count() - 1);
          f->is_repeated() ? reflection->AddEnum(&message, f, value)
                           : reflection->SetEnum(&message, f, value);
          break;
        }
        case FieldDescriptor::CPPTYPE_STRING:
          f->is_repeated() ? reflection->AddString(&message, f, "s" + std::to_string(v))
                           : reflection->SetString(&message, f, "s" + std::to_string(v));
          break;
        case FieldDescriptor::CPPTYPE_MESSAGE:
          if (depth < 4) {
            fill(f->is_repeated() ? *reflection->AddMessage(&message, f)
                                  : *reflection->MutableMessage(&message, f),
                 depth + 1);
          }
          break;
      }
    }
  }
}

TEST(WireProtocol, EveryPayloadKindRoundTrips) {
  const auto* descriptor = v1::Envelope::descriptor();
  const auto* payload = descriptor->FindOneofByName("payload");
  ASSERT_NE(payload, nullptr);
  ASSERT_GE(payload->field_count(), 16);
  for (int i = 0; i < payload->field_count(); ++i) {
    const FieldDescriptor* field = payload->field(i);
    SCOPED_TRACE(field->name());
    v1::Envelope envelope;
    fill(envelope, 0);  // protocol_version, sequence, sender
    fill(*envelope.GetReflection()->MutableMessage(&envelope, field), 1);
    ASSERT_EQ(static_cast<int>(envelope.payload_case()), field->number());

    const v1::Envelope decoded = decode(encode(envelope));
    EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(envelope, decoded))
        << envelope.DebugString() << "\nvs\n"
        << decoded.DebugString();
    EXPECT_EQ(payload_name(decoded), field->name());
    EXPECT_EQ(decoded.sequence(), envelope.sequence());
    EXPECT_NE(decoded.sequence(), 0u);
  }
}

TEST(WireProtocol, PayloadNames) {
  v1::Envelope envelope;
  EXPECT_EQ(payload_name(envelope), "(no payload)");
  envelope.mutable_fem_advance()->set_increment(3);
  EXPECT_EQ(payload_name(envelope), "fem_advance");
  envelope.mutable_dem_advance();
  EXPECT_EQ(payload_name(envelope), "dem_advance");
  EXPECT_EQ(payload_name(v1::Envelope::kShutdownAck), "shutdown_ack");
  EXPECT_EQ(role_name(v1::ROLE_FEM), "FEM");
  EXPECT_EQ(error_code_name(v1::ERROR_CODE_INVALID_SETUP), "INVALID_SETUP");
}

TEST(WireProtocol, OversizeEncodeAndDecodeAreRefused) {
  v1::Envelope envelope;
  for (int i = 0; i < 1000; ++i) envelope.mutable_dem_report()->mutable_frame()->add_position(i);
  const std::string bytes = encode(envelope);
  ASSERT_GT(bytes.size(), 1000u);
  try {
    encode(envelope, 1000);
    FAIL() << "encode above the limit succeeded";
  } catch (const ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("'dem_report'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("above the message limit of 1000 bytes"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(decode(bytes, 1000), ProtocolError);
  EXPECT_NO_THROW(decode(bytes, bytes.size()));
}

TEST(WireProtocol, GarbageIsNotAnEnvelope) {
  const std::string garbage(12, '\xff');
  try {
    decode(garbage);
    FAIL() << "garbage decoded";
  } catch (const ProtocolError& e) {
    EXPECT_NE(std::string(e.what()).find("not a mushy.v1.Envelope"), std::string::npos);
  }
}

}  // namespace
}  // namespace mushy::wire
