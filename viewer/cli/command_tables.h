// The tables behind the CSV commands (profile, lit, mc): filled by the python module work.
#pragma once
