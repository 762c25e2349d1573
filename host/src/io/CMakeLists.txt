# module io: sources are added as the module is written
