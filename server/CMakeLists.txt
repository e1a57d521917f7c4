# pushmog-server: the planning service (cpp-httplib routes over the api/ contract).
