#include "command_tables.h"
