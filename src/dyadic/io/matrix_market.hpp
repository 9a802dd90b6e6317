#pragma once
// placeholder: written by the CLI work
