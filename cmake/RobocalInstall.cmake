# Install rules and the exported package; filled by the plugin-ABI work.
