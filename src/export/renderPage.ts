// Headless render entry for the command line (filled in by the export module).
export {};
