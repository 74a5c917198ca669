#pragma once
namespace fabric {
const char* Version();
}
