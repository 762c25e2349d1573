# module verify: sources are added as the module is written
