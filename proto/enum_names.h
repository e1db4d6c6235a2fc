#pragma once
// The contract's enumerations as a case key's values, by one naming convention: a value's key
// name is its proto name without the enum's prefix, lower case, '_' written '-'
// (LiquidModel LIQUID_MODEL_CELLS_VOLUME <-> "cells-volume"). The _UNSPECIFIED = 0 value has no
// key name. The schema takes a key's allowed values from here, the orchestrator sends the enum,
// and a service turns an enum it does not handle into a message in the case's own words.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/generated_enum_reflection.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mushy::contract {

// "LIQUID_MODEL_" for LiquidModel.
std::string enum_prefix(const google::protobuf::EnumDescriptor& e);
// Key names of every value but the unspecified one, in declaration order.
std::vector<std::string> key_values(const google::protobuf::EnumDescriptor& e);
// The key name of `number`; nullopt for the unspecified value or a number not declared.
std::optional<std::string> key_value(const google::protobuf::EnumDescriptor& e, int number);
// The value a key name stands for; nullptr when there is none.
const google::protobuf::EnumValueDescriptor* value_of(const google::protobuf::EnumDescriptor& e,
                                                      std::string_view key_name);
// The key name of `number`, else std::invalid_argument "<key> = <n> (unset or unknown): allowed
// are ..." (a setup that did not come from a validated case).
std::string require_key_value(const google::protobuf::EnumDescriptor& e, int number,
                              std::string_view key);
// "a, b, c": `allowed` joined for messages.
std::string join_values(const std::vector<std::string>& allowed);

template <class E>
std::string require_key_value(E value, std::string_view key) {
  return require_key_value(*google::protobuf::GetEnumDescriptor<E>(), static_cast<int>(value), key);
}

template <class E>
std::vector<std::string> key_values() {
  return key_values(*google::protobuf::GetEnumDescriptor<E>());
}

}  // namespace mushy::contract
