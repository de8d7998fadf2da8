# cfgail binary
